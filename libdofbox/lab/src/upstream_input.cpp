#include "dofbox/lab/upstream_input.hpp"

#include <iostream>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/lab/exercise.hpp"

namespace dofbox {
namespace fs = std::filesystem;
namespace {

std::string text_at_status_reason(const nlohmann::json& summary) {
  if (summary.is_object() && summary.contains("provenance") && summary["provenance"].is_object() &&
      summary["provenance"].contains("status_reason") && summary["provenance"]["status_reason"].is_string()) {
    return summary["provenance"]["status_reason"].get<std::string>();
  }
  return {};
}

}  // namespace

CLI::Validator upstream_from_check() {
  return CLI::Validator(
      [](std::string& text) {
        if (text.empty()) return std::string("empty: give bench, simulated or a summary.json");
        if (text == "bench" || text == "simulated") return std::string();
        std::error_code ec;
        fs::path p(text);
        if (fs::is_directory(p, ec)) p /= "summary.json";
        if (!fs::is_regular_file(p, ec)) {
          return fmt::format("{}: no such summary.json (give bench, simulated, or a summary.json or run folder)", text);
        }
        return std::string();
      },
      "bench|simulated|PATH");
}

CLI::Option* add_from_option(CLI::App& app, std::string& from, std::string_view upstream) {
  return app
      .add_option("--from", from,
                  fmt::format("{}'s run to use: bench, simulated, or its summary.json (default: the newest run, "
                              "bench or simulated)",
                              upstream))
      ->check(upstream_from_check());
}

std::optional<UpstreamResult> upstream_input(Exercise& ex, std::string_view upstream, const std::string& from) {
  const fs::path root = ex.options().out.empty() ? ResultFolder::default_root() : ex.options().out;
  const UpstreamChoice choice = UpstreamChoice::parse(from);
  std::optional<UpstreamResult> found = find_upstream_result(root, upstream, choice);
  if (!found) {
    if (choice.source == UpstreamSource::newest) {
      fmt::print(ex.out(), "input: {}: no run in {}\n", upstream, (root / std::string(upstream)).string());
      return std::nullopt;
    }
    throw Error(fmt::format("--from {}: no complete {} run of {} in {}", from, from, upstream,
                            (root / std::string(upstream)).string()));
  }
  fmt::print(ex.out(), "input: {}: {}\n", upstream, describe(*found));
  if (found->suspect()) {
    std::cerr << fmt::format("warning: {} is suspect (its plausibility checks failed); see its summary.json\n",
                             found->summary_path.string());
  }
  ex.record_input(found->input);
  if (found->unfinished()) {
    // Only a run named by its path gets here (the searches pass unfinished runs over):
    // the person chose it, so it is used, and what is built on it is marked.
    std::string reason = fmt::format("input {} is a run whose status is {}", found->summary_path.string(),
                                     found->input.status);
    const std::string why = text_at_status_reason(found->summary);
    if (!why.empty()) reason += fmt::format(" ({})", why);
    std::cerr << fmt::format("warning: {}; this run will be suspect\n", reason);
    ex.mark_suspect("upstream_status", reason);
  }
  return found;
}

EfficiencyChoice choose_efficiency(double option, const UpstreamResult* ex01, bool explicit_choice, double nominal,
                                   std::ostream& warnings) {
  if (option > 0.0) return {option, "--efficiency"};
  if (ex01 != nullptr) {
    const nlohmann::json& j = ex01->summary;
    std::string found = "no such entry";
    if (j.contains("results") && j["results"].is_object() && j["results"].contains("efficiency")) {
      const nlohmann::json& e = j["results"]["efficiency"];
      if (e.is_object() && e.contains("value") && e["value"].is_number()) {
        const double v = e["value"].get<double>();
        if (v > 0.0 && v <= 1.0) return {v, ex01->summary_path.string()};
        found = fmt::format("{}", v);
      } else {
        found = (e.is_object() && e.contains("value") ? e["value"] : e).dump();
        if (found.size() > 60) found = found.substr(0, 57) + "...";
      }
    }
    const std::string why = fmt::format("{} has no usable results.efficiency (found {}; a number in (0, 1])",
                                        ex01->summary_path.string(), found);
    if (explicit_choice) throw Error(why);
    warnings << "warning: " << why << "; using the nominal\n";
  }
  return {nominal, "nominal (data/module.toml reducer.mesh_efficiency; run ex01 or give --efficiency)"};
}

EfficiencyChoice efficiency_input(Exercise& ex, double option, const std::string& from, double nominal) {
  std::optional<UpstreamResult> ex01;
  if (option <= 0.0) ex01 = upstream_input(ex, "ex01_reducer_efficiency", from);
  const EfficiencyChoice eta = choose_efficiency(option, ex01 ? &*ex01 : nullptr, !from.empty(), nominal, std::cerr);
  fmt::print(ex.out(), "efficiency {:.3f} from {}\n", eta.value, eta.source);
  return eta;
}

}  // namespace dofbox

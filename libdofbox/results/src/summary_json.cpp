#include "dofbox/results/summary_json.hpp"

#include "dofbox/base/version.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "dofbox/base/atomic_file.hpp"

namespace dofbox {
namespace {

nlohmann::json number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

}  // namespace

std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::complete:
      return "complete";
    case RunStatus::interrupted:
      return "interrupted";
    case RunStatus::failed:
      return "failed";
  }
  return "failed";
}

void Summary::set_result(std::string name, double value, std::string unit) {
  set_result(std::move(name), std::vector<double>{value}, std::move(unit));
}

void Summary::set_result(std::string name, std::vector<double> values, std::string unit) {
  require_valid_result_name(name, "result");
  results[std::move(name)] = ResultValue{std::move(values), std::move(unit)};
}

std::string Summary::status() const {
  if (provenance.status != RunStatus::complete) return std::string(to_string(provenance.status));
  return std::string(result_status(plausibility));
}

std::string iso8601_utc_now() {
  std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

nlohmann::json to_json(const Summary& summary) {
  nlohmann::json results = nlohmann::json::object();
  for (const auto& [name, result] : summary.results) {
    nlohmann::json value;
    if (result.values.size() == 1) {
      value = number(result.values.front());
    } else {
      value = nlohmann::json::array();
      for (double v : result.values) value.push_back(number(v));
    }
    results[name] = {{"value", value}, {"unit", result.unit}};
  }
  nlohmann::json parameters = nlohmann::json::object();
  for (const auto& [name, value] : summary.parameters) {
    if (const double* x = std::get_if<double>(&value)) {
      parameters[name] = number(*x);
    } else {
      parameters[name] = std::get<std::string>(value);
    }
  }
  nlohmann::json columns = nlohmann::json::array();
  for (const CsvColumn& column : summary.columns) {
    columns.push_back(
        {{"name", column.header()}, {"quantity", column.quantity}, {"unit", column.unit}});
  }
  const Provenance& p = summary.provenance;
  nlohmann::json provenance = {
      {"toolkit", "dofbox"},
      {"version", DOFBOX_VERSION},
      {"bench", p.bench},
      {"seed", p.seed ? nlohmann::json(*p.seed) : nlohmann::json(nullptr)},
      {"date", p.date_utc.empty() ? iso8601_utc_now() : p.date_utc},
      {"status", std::string(to_string(p.status))},
      {"command_line", p.command_line},
  };
  if (!p.status_reason.empty()) provenance["status_reason"] = p.status_reason;
  if (!p.inputs.empty()) {
    nlohmann::json inputs = nlohmann::json::array();
    for (const ProvenanceInput& input : p.inputs) {
      inputs.push_back({{"exercise", input.exercise},
                        {"path", input.path},
                        {"bench", input.bench},
                        {"date", input.date_utc},
                        {"status", input.status}});
    }
    provenance["inputs"] = inputs;
  }
  if (!p.program.empty()) provenance["program"] = p.program;
  nlohmann::json checks = nlohmann::json::array();
  for (const PlausibilityCheck& check : summary.plausibility.checks()) {
    checks.push_back({{"name", check.name}, {"passed", check.passed}, {"detail", check.detail}});
  }
  return {{"exercise", summary.exercise},
          {"results", results},
          {"parameters", parameters},
          {"columns", columns},
          {"provenance", provenance},
          {"status", summary.status()},
          {"checks", checks},
          {"suspect_reasons", summary.plausibility.reasons()}};
}

void write_summary_json(const std::filesystem::path& path, const Summary& summary) {
  // Invalid UTF-8 in a string would make dump() throw: replace it, a summary must be written.
  std::string text =
      to_json(summary).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  write_file_atomically(path, text);
}

nlohmann::json read_summary_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("cannot read summary '{}'", path.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("summary '{}' is not valid JSON: {}", path.string(), e.what()));
  }
}

}  // namespace dofbox

#include "dofbox/results/upstream_result.hpp"

#include <algorithm>
#include <system_error>

#include <fmt/format.h>

#include "dofbox/base/errors.hpp"

namespace dofbox {
namespace fs = std::filesystem;

UpstreamChoice UpstreamChoice::parse(std::string_view from) {
  if (from.empty()) return {};
  if (from == "bench") return {UpstreamSource::bench, {}};
  if (from == "simulated") return {UpstreamSource::simulated, {}};
  return {UpstreamSource::path, fs::path(from)};
}

namespace {

std::string text_at(const nlohmann::json& j, const char* a, const char* b = nullptr) {
  if (!j.is_object() || !j.contains(a)) return {};
  const nlohmann::json* v = &j[a];
  if (b != nullptr) {
    if (!v->is_object() || !v->contains(b)) return {};
    v = &(*v)[b];
  }
  return v->is_string() ? v->get<std::string>() : std::string();
}

}  // namespace

UpstreamResult read_upstream_result(const fs::path& summary_path) {
  UpstreamResult r;
  r.summary_path = summary_path;
  r.summary = read_summary_json(summary_path);
  if (!r.summary.is_object()) throw Error(fmt::format("summary '{}' is not a JSON object", summary_path.string()));
  r.input.exercise = text_at(r.summary, "exercise");
  r.input.path = summary_path.string();
  r.input.bench = text_at(r.summary, "provenance", "bench");
  if (r.input.bench.empty()) r.input.bench = "simulated";
  r.input.date_utc = text_at(r.summary, "provenance", "date");
  r.input.status = text_at(r.summary, "status");
  if (r.input.status.empty()) {
    const std::string run = text_at(r.summary, "provenance", "status");
    r.input.status = run == "interrupted" || run == "failed" ? run : "ok";
  }
  return r;
}

std::vector<UpstreamResult> list_exercise_runs(const fs::path& root, std::string_view exercise) {
  std::vector<UpstreamResult> runs;
  const fs::path directory = root / std::string(exercise);
  auto add = [&](const fs::path& summary) {
    std::error_code ec;
    if (!fs::is_regular_file(summary, ec)) return;
    try {
      runs.push_back(read_upstream_result(summary));
    } catch (const std::exception&) {
      // a half-written or foreign file: not a run to build on
    }
  };
  add(directory / "summary.json");
  std::error_code ec;
  std::vector<fs::path> bench_runs;
  for (fs::directory_iterator it(directory / "runs", ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_directory(ec)) bench_runs.push_back(it->path());
  }
  std::sort(bench_runs.begin(), bench_runs.end());
  for (const fs::path& run : bench_runs) add(run / "summary.json");
  return runs;
}

std::optional<UpstreamResult> find_upstream_result(const fs::path& root, std::string_view exercise,
                                                   const UpstreamChoice& choice) {
  if (choice.source == UpstreamSource::path) {
    std::error_code ec;
    fs::path summary = choice.path;
    if (fs::is_directory(summary, ec)) summary /= "summary.json";
    if (!fs::is_regular_file(summary, ec)) {
      throw Error(fmt::format("--from {}: no such summary.json (a summary.json of {} or its run folder)",
                              choice.path.string(), exercise));
    }
    UpstreamResult r = read_upstream_result(summary);
    if (r.input.exercise != exercise) {
      throw Error(fmt::format("--from {}: a summary of '{}', not of {}", summary.string(), r.input.exercise, exercise));
    }
    return r;
  }
  std::optional<UpstreamResult> best;
  for (UpstreamResult& r : list_exercise_runs(root, exercise)) {
    if (r.unfinished()) continue;
    if (choice.source == UpstreamSource::bench && !r.bench()) continue;
    if (choice.source == UpstreamSource::simulated && r.bench()) continue;
    // ISO 8601 UTC strings of one format order as the times; a tie goes to the bench.
    const bool newer = !best || r.input.date_utc > best->input.date_utc ||
                       (r.input.date_utc == best->input.date_utc && r.bench() && !best->bench());
    if (newer) best = std::move(r);
  }
  return best;
}

std::string describe(const UpstreamResult& r) {
  return fmt::format("{} (bench {}, {}, status {})", r.summary_path.string(), r.input.bench,
                     r.input.date_utc.empty() ? "no date" : r.input.date_utc, r.input.status);
}

}  // namespace dofbox

#pragma once
// The earlier result an exercise builds on (the handout's chain: ex04 and ex05 read
// ex01's efficiency, ex06 reads ex05's gains), found in the results root the way
// result_folder.hpp lays it out:
//
//   <root>/<exercise>/summary.json           the simulated run
//   <root>/<exercise>/runs/<stamp>/summary.json   each bench run (`latest`: the newest)
//
// By default the NEWEST run is used, bench or simulated, compared by provenance.date
// (a tie goes to the bench run: the student's own measurement); a run whose status is
// "interrupted" or "failed" is passed over (it lacks results). `bench` / `simulated`
// restrict the choice; a path names one summary.json (or a run folder holding one) and
// must exist and be a summary of that exercise; an unfinished run named so is used, and
// the run built on it is suspect (lab/upstream_input.hpp).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "dofbox/results/summary_json.hpp"

namespace dofbox {

enum class UpstreamSource { newest, bench, simulated, path };

/// What `--from` asked for.
struct UpstreamChoice {
  UpstreamSource source{UpstreamSource::newest};
  std::filesystem::path path{};  ///< UpstreamSource::path only

  /// "" -> newest, "bench", "simulated", anything else -> a path.
  static UpstreamChoice parse(std::string_view from);
};

/// One run's summary.json, read.
struct UpstreamResult {
  std::filesystem::path summary_path;
  nlohmann::json summary;
  ProvenanceInput input;  ///< exercise, path, bench, date, status: for Provenance::inputs
  bool bench() const { return input.bench != "simulated"; }
  bool suspect() const { return input.status == "suspect"; }
  bool interrupted() const { return input.status == "interrupted"; }
  bool failed() const { return input.status == "failed"; }
  /// Interrupted or failed: it lacks some of its results.
  bool unfinished() const { return interrupted() || failed(); }
};

/// Reads one summary.json as an UpstreamResult (status: the top-level "status", else
/// provenance.status mapped to "ok" / "interrupted" / "failed"). Throws Error naming the file.
UpstreamResult read_upstream_result(const std::filesystem::path& summary_path);

/// Every run of `exercise` under `results_root` with a readable summary.json: the
/// simulated one first, then runs/* in name order. Unreadable summaries are skipped.
std::vector<UpstreamResult> list_exercise_runs(const std::filesystem::path& results_root,
                                               std::string_view exercise);

/// The run `choice` designates; nullopt when there is none (newest / bench /
/// simulated). For a path: throws Error when it does not exist, holds no summary.json,
/// or is a summary of another exercise.
std::optional<UpstreamResult> find_upstream_result(const std::filesystem::path& results_root,
                                                   std::string_view exercise, const UpstreamChoice& choice);

/// One line: "<path> (bench <bench>, <date>, status <status>)".
std::string describe(const UpstreamResult& result);

}  // namespace dofbox

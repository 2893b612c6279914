#pragma once
// summary.json of a result folder: the key results with their units, the parameters
// used, the columns of data.csv and the provenance of the run. Layout (docs/results.md):
//
//   { "exercise": "ex01_reducer_efficiency",
//     "results": { "efficiency": { "value": 0.62, "unit": "" }, ... },
//     "parameters": { "load_Nm": 0.3, "motor": "RE-max 17" },
//     "columns": [ { "name": "time_s", "quantity": "time", "unit": "s" }, ... ],
//     "provenance": { "toolkit": "dofbox", "version": "0.1.0", "bench": "simulated",
//                     "seed": 42, "date": "2025-03-01T12:00:00Z",
//                     "status": "complete", "command_line": ["ex01", "--simulated"],
//                     "program": "student_gait",   // only for a program of one's own
//                     "inputs": [ { "exercise": "ex01_reducer_efficiency", "path": "...",
//                                   "bench": "/dev/ttyUSB0", "date": "...", "status": "ok" } ] },
//     "status": "ok",            // "ok", "suspect" (a plausibility check failed),
//                                // "interrupted" or "failed" (provenance.status, its
//                                // reason in provenance.status_reason); plausibility.hpp
//     "checks": [ { "name": "efficiency", "passed": true, "detail": "..." } ],
//     "suspect_reasons": [ "..." ] }
//
// A unit is a string; "" means dimensionless (never omitted). Non-finite numbers are
// written as null. The file is replaced atomically.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "dofbox/results/csv_log.hpp"
#include "dofbox/base/errors.hpp"
#include "dofbox/results/parameter_set.hpp"
#include "dofbox/results/plausibility.hpp"

namespace dofbox {

/// Whether the run measured everything it meant to: complete; interrupted (Ctrl-C,
/// SIGTERM); failed (an error: end of input at a prompt, a bus error, ...). An
/// interrupted or failed run keeps what it measured; Provenance::status_reason says why.
enum class RunStatus { complete, interrupted, failed };

std::string_view to_string(RunStatus status);

/// An earlier result this run used (ex05 reads ex01's efficiency, ...).
struct ProvenanceInput {
  std::string exercise{};  ///< e.g. "ex01_reducer_efficiency"
  std::string path{};      ///< the summary.json read
  std::string bench{};     ///< its provenance.bench ("simulated" or the port)
  std::string date_utc{};  ///< its provenance.date
  std::string status{};    ///< its status ("ok", "suspect", "interrupted", "failed")
};

/// Where the data came from and how to reproduce it.
struct Provenance {
  std::string bench{"simulated"};             ///< "simulated", or the serial port path.
  std::optional<std::uint64_t> seed{};        ///< Random seed of the simulation, if any.
  std::vector<std::string> command_line{};    ///< argv of the program.
  std::string date_utc{};                     ///< ISO 8601 UTC; "" = now, at writing.
  RunStatus status{RunStatus::complete};
  std::string status_reason{};                ///< Why a run is interrupted or failed ("" if complete).
  std::vector<ProvenanceInput> inputs{};      ///< Earlier results used, if any.
  /// A program of one's own that made the run ("student_gait"); "" for the toolkit's
  /// exercises (written only when set).
  std::string program{};
};

/// One key result: a number (or a list of numbers) with its unit ("" = dimensionless).
struct ResultValue {
  std::vector<double> values{};  ///< One value is written as a number, several as a list.
  std::string unit{};
};

struct Summary {
  std::string exercise{};                                  ///< e.g. "ex01_reducer_efficiency"
  std::map<std::string, ResultValue, std::less<>> results{};
  ParameterSet parameters{};
  std::vector<CsvColumn> columns{};
  Provenance provenance{};
  Plausibility plausibility{};                             ///< checks of the results

  /// "interrupted" / "failed" if the run was, else result_status(plausibility) ("ok" /
  /// "suspect").
  std::string status() const;

  /// Adds (or replaces) a scalar result; throws Error for an invalid name.
  void set_result(std::string name, double value, std::string unit);
  /// Adds (or replaces) a list result; throws Error for an invalid name.
  void set_result(std::string name, std::vector<double> values, std::string unit);
};

/// The JSON document of a summary (provenance.date filled with now if empty).
nlohmann::json to_json(const Summary& summary);

/// Writes to_json(summary) to `path` atomically (2-space indent). Throws Error
/// naming `path` on failure; an earlier file then stays intact.
void write_summary_json(const std::filesystem::path& path, const Summary& summary);

/// Parses a summary.json (for tools and tests). Throws Error naming the file.
nlohmann::json read_summary_json(const std::filesystem::path& path);

/// Current time as ISO 8601 UTC with second resolution: "2025-03-01T12:00:00Z".
std::string iso8601_utc_now();

}  // namespace dofbox

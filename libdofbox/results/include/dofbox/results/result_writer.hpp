#pragma once
// One run's results, composed: data.csv rows as they are measured, then data.mat and
// summary.json at the end. The usual shape of an exercise's main:
//
//   dofbox::ResultFolder folder(root, "ex01_reducer_efficiency", simulated);
//   dofbox::ResultWriter out(folder, {{"load", "Nm"}, {"current", "A"}}, parameters,
//                            provenance);
//   for (...) out.append({load_Nm, current_A});      // on disk at once
//   out.set_result("efficiency", eta, "");
//   out.finish(dofbox::RunStatus::complete);          // data.mat + summary.json
//
// data.mat holds every CSV column as an n x 1 variable named by its header, the
// struct `parameters`, the struct `units` (column header -> unit) and the strings
// `exercise`, `bench`, `status` (complete / interrupted / failed), `status_reason`, `date`,
// `result_status` (ok / suspect / interrupted / failed) and `suspect_reasons` (one
// reason per line);
// extra variables via mat().
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "dofbox/results/csv_log.hpp"
#include "dofbox/results/mat_file.hpp"
#include "dofbox/results/parameter_set.hpp"
#include "dofbox/results/result_folder.hpp"
#include "dofbox/results/summary_json.hpp"

namespace dofbox {

class ResultWriter {
 public:
  /// Opens data.csv in `folder` and writes its header. Throws Error (CsvLog).
  ResultWriter(const ResultFolder& folder, std::vector<CsvColumn> columns,
               ParameterSet parameters, Provenance provenance);
  /// If finish() was not called (an exception is unwinding), writes data.mat and
  /// summary.json with status "interrupted"; errors are swallowed here.
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  /// One row of data.csv (see CsvLog::append).
  void append(std::span<const double> row) { log_.append(row); }
  void append(std::initializer_list<double> row) { log_.append(row); }

  void set_result(std::string name, double value, std::string unit);
  void set_result(std::string name, std::vector<double> values, std::string unit);

  /// Extra MAT variables (matrices, strings) written by finish().
  MatWriter& mat() { return mat_; }
  const CsvLog& log() const { return log_; }
  Summary& summary() { return summary_; }
  const Summary& summary() const { return summary_; }
  /// The plausibility checks of this run's results (written by finish()).
  Plausibility& plausibility() { return summary_.plausibility; }

  /// Writes data.mat then summary.json, both atomically, with `status` and, for an
  /// interrupted or failed run, `reason` (what stopped it: "Ctrl-C (SIGINT)", the error).
  /// Throws Error; calling it twice is an error.
  void finish(RunStatus status, std::string reason = {});
  bool finished() const { return finished_; }

 private:
  std::filesystem::path mat_path_;
  std::filesystem::path summary_path_;
  CsvLog log_;
  MatWriter mat_;
  Summary summary_;
  bool finished_{false};
};

}  // namespace dofbox

#include "dofbox/results/result_writer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace dofbox {

ResultWriter::ResultWriter(const ResultFolder& folder, std::vector<CsvColumn> columns,
                           ParameterSet parameters, Provenance provenance)
    : mat_path_(folder.mat_path()),
      summary_path_(folder.summary_path()),
      log_(folder.csv_path(), columns) {
  summary_.exercise = folder.exercise();
  summary_.columns = std::move(columns);
  summary_.parameters = std::move(parameters);
  summary_.provenance = std::move(provenance);
  for (const auto& [name, value] : summary_.parameters) {
    require_valid_result_name(name, "parameter");
  }
  for (const CsvColumn& column : summary_.columns) {
    for (const char* reserved : {"parameters", "units", "exercise", "bench", "status", "status_reason", "date",
                                 "result_status", "suspect_reasons"}) {
      if (column.header() == reserved) {
        throw Error(fmt::format("column '{}' of '{}' clashes with the data.mat variable of that "
                                "name: rename it",
                                reserved, log_.path().string()));
      }
    }
  }
}

ResultWriter::~ResultWriter() {
  if (finished_) return;
  try {
    finish(RunStatus::interrupted, "the program ended before its results were finished");
  } catch (...) {
    // The rows are already in data.csv; nothing more can be done while unwinding.
  }
}

void ResultWriter::set_result(std::string name, double value, std::string unit) {
  summary_.set_result(std::move(name), value, std::move(unit));
}

void ResultWriter::set_result(std::string name, std::vector<double> values, std::string unit) {
  summary_.set_result(std::move(name), std::move(values), std::move(unit));
}

void ResultWriter::finish(RunStatus status, std::string reason) {
  if (finished_) throw Error(fmt::format("results in '{}' already finished", mat_path_.string()));
  finished_ = true;
  log_.sync();
  summary_.provenance.status = status;
  summary_.provenance.status_reason = status == RunStatus::complete ? std::string() : std::move(reason);
  if (summary_.provenance.date_utc.empty()) summary_.provenance.date_utc = iso8601_utc_now();

  MatWriter mat = mat_;
  ParameterSet units;
  for (std::size_t i = 0; i < log_.width(); ++i) {
    const CsvColumn& column = log_.columns()[i];
    mat.add_column(column.header(), log_.column(i));
    units.emplace(column.header(), column.unit);
  }
  mat.add_struct("parameters", summary_.parameters);
  mat.add_struct("units", units);
  mat.add_string("exercise", summary_.exercise);
  mat.add_string("bench", summary_.provenance.bench);
  mat.add_string("status", std::string(to_string(status)));
  if (!summary_.provenance.status_reason.empty()) mat.add_string("status_reason", summary_.provenance.status_reason);
  mat.add_string("date", summary_.provenance.date_utc);
  mat.add_string("result_status", summary_.status());
  mat.add_string("suspect_reasons", fmt::format("{}", fmt::join(summary_.plausibility.reasons(), "\n")));
  mat.write(mat_path_);
  write_summary_json(summary_path_, summary_);
}

}  // namespace dofbox

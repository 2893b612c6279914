#pragma once
// Exercise 9's record of a walk (handout 5.5.1.4), written once for every program that
// walks the robot with GaitStreamer: ex09_gait_control and a program of one's own
// (gait_run_record.hpp). data.csv gets a row every kGaitLogPeriod_s of bench time and
// at each segment's first cycle: time, command +1/-1/0, segment index, displacement of
// the centre of mass since the start and its speed over the interval (simulated robot;
// NaN at a bench), bus cycles per second over the interval. finish() adds the results
// `displacement` (simulated robot) and `bus_cycles`, and the checks that the robot went
// the commanded way.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "dofbox/lab/gait_streaming.hpp"
#include "dofbox/results/csv_log.hpp"
#include "dofbox/results/parameter_set.hpp"
#include "dofbox/results/plausibility.hpp"
#include "dofbox/results/result_writer.hpp"

namespace dofbox {

/// Period of data.csv's rows [s of bench time]: 50 Hz (the bus cycles at ~150-300 Hz).
inline constexpr double kGaitLogPeriod_s = 0.02;

/// The columns of data.csv: time, command, segment, displacement, speed, cycle_rate.
std::vector<CsvColumn> gait_run_columns();
/// The parameters of summary.json: the gait's name, the plan, the log period.
ParameterSet gait_run_parameters(const Gait& gait, const std::string& plan);

/// Plausibility (simulated robot: finite displacements): the segments commanded
/// forwards moved the robot forwards (their displacements sum to > 0), those commanded
/// backwards backwards. `segment_end_displacement_m[i]`: since the start, at the end
/// of `segments[i]`.
void check_gait_directions(const std::vector<GaitSegmentReport>& segments,
                           const std::vector<double>& segment_end_displacement_m, Plausibility& plausibility);

class GaitRunLog {
 public:
  /// Rows go to `results` (opened with gait_run_columns()); `true_x_m` gives the robot's
  /// true centre-of-mass x [m] now (NaN at a bench). Both must outlive the log.
  GaitRunLog(ResultWriter& results, std::function<double()> true_x_m);

  /// For GaitStreamer::run's per-cycle callback (always returns true). A cycle belongs
  /// to the segment after the last one given to on_segment().
  bool on_cycle(const GaitCycle& cycle);
  /// After each segment (GaitStreamer::run's report); returns the displacement since
  /// the start at its end [m] (NaN at a bench).
  double on_segment(const GaitSegmentReport& segment);
  /// The results displacement and bus_cycles, and check_gait_directions(); does not
  /// finish the writer.
  void finish(std::size_t bus_cycles);

  const std::vector<GaitSegmentReport>& segments() const { return segments_; }
  const std::vector<double>& segment_end_displacement_m() const { return segment_end_displacement_m_; }
  /// Since the start [m], now (NaN at a bench).
  double displacement_m() const { return true_x_m_() - x_start_m_; }

 private:
  ResultWriter& results_;
  std::function<double()> true_x_m_;
  double x_start_m_;
  double last_time_s_;
  double last_displacement_m_;
  std::size_t last_cycle_{0};
  std::size_t last_segment_;
  std::vector<GaitSegmentReport> segments_;
  std::vector<double> segment_end_displacement_m_;
};

}  // namespace dofbox

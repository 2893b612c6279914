#include "dofbox/lab/gait_run_log.hpp"

#include <cmath>

#include <fmt/format.h>

namespace dofbox {

std::vector<CsvColumn> gait_run_columns() {
  return {{"time", "s"}, {"command", ""}, {"segment", ""}, {"displacement", "m"}, {"speed", "m_per_s"},
          {"cycle_rate", "Hz"}};
}

ParameterSet gait_run_parameters(const Gait& gait, const std::string& plan) {
  return ParameterSet{{"gait", gait.name}, {"plan", plan}, {"log_period_s", kGaitLogPeriod_s}};
}

GaitRunLog::GaitRunLog(ResultWriter& results, std::function<double()> true_x_m)
    : results_(results),
      true_x_m_(std::move(true_x_m)),
      x_start_m_(true_x_m_()),
      last_time_s_(NAN),
      last_displacement_m_(NAN),
      last_segment_(static_cast<std::size_t>(-1)) {}

bool GaitRunLog::on_cycle(const GaitCycle& c) {
  const std::size_t segment = segments_.size();
  const bool new_segment = segment != last_segment_;
  if (!new_segment && c.end_time_s - last_time_s_ < kGaitLogPeriod_s) return true;
  const double x = displacement_m();
  const double dt = c.end_time_s - last_time_s_;
  const double speed = std::isfinite(dt) && dt > 0.0 ? (x - last_displacement_m_) / dt : NAN;
  const double rate = std::isfinite(dt) && dt > 0.0 ? static_cast<double>(c.index - last_cycle_) / dt : NAN;
  const double command = c.command == GaitCommand::forwards ? 1.0 : c.command == GaitCommand::backwards ? -1.0 : 0.0;
  results_.append({c.end_time_s, command, static_cast<double>(segment), x, speed, rate});
  last_time_s_ = c.end_time_s;
  last_displacement_m_ = x;
  last_cycle_ = c.index;
  last_segment_ = segment;
  return true;
}

double GaitRunLog::on_segment(const GaitSegmentReport& segment) {
  const double x = displacement_m();
  segments_.push_back(segment);
  segment_end_displacement_m_.push_back(x);
  return x;
}

void GaitRunLog::finish(std::size_t bus_cycles) {
  results_.set_result("displacement", displacement_m(), "m");
  results_.set_result("bus_cycles", static_cast<double>(bus_cycles), "");
  check_gait_directions(segments_, segment_end_displacement_m_, results_.plausibility());
}

void check_gait_directions(const std::vector<GaitSegmentReport>& segments,
                           const std::vector<double>& segment_end_displacement_m, Plausibility& p) {
  // The robot advanced in the commanded direction (simulated robot only: at a bench
  // nothing measures where it went).
  double forwards = 0.0, backwards = 0.0, before = 0.0;
  bool any_forwards = false, any_backwards = false;
  for (std::size_t i = 0; i < segments.size() && i < segment_end_displacement_m.size(); ++i) {
    const double end = segment_end_displacement_m[i];
    if (!std::isfinite(end)) return;
    const GaitCommand c = segments[i].segment.command;
    if (c == GaitCommand::forwards) {
      forwards += end - before;
      any_forwards = true;
    } else if (c == GaitCommand::backwards) {
      backwards += end - before;
      any_backwards = true;
    }
    before = end;
  }
  if (any_forwards) {
    p.check("advanced_forwards", forwards > 0.0,
            fmt::format("the segments commanded forwards moved the robot {:+.1f} mm", forwards * 1e3));
  }
  if (any_backwards) {
    p.check("advanced_backwards", backwards < 0.0,
            fmt::format("the segments commanded backwards moved the robot {:+.1f} mm", backwards * 1e3));
  }
}

}  // namespace dofbox

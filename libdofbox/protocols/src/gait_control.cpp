#include "dofbox/protocols/gait_control.hpp"

#include <cmath>
#include <istream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/sim_robot/robot_bench.hpp"

namespace dofbox {

double robot_true_x_m(Exercise& ex) {
  double x = NAN;
  if (RobotBench* rb = ex.simulated_robot()) {
    rb->with_world([&](RobotWorld& w, std::vector<ModuleJointDrive*>&) { x = w.centre_of_mass_m().x(); });
  }
  return x;
}

GaitControlRun run_gait_control(Exercise& ex, std::string plan_text, std::istream& keys) {
  std::ostream& out = ex.out();
  const Gait& gait = ex.gait();
  if (plan_text.empty() && ex.options().yes) {
    plan_text = kDefaultGaitDemonstration;
    fmt::print(out, "no --plan with --yes: running {}\n", plan_text);
  }
  const std::vector<GaitSegment> plan = parse_gait_plan(plan_text, gait.period_s);
  GaitStreamer streamer(ex.bus(), ex.clock(), ex.modules(), gait);
  streamer.set_command_observer(ex.annotator());  // the video overlay (issue 11)
  streamer.set_pose_sink(ex.pose_sink());       // a real bench: the live view and video from encoder readings
  streamer.program_joints();
  ResultWriter& results = ex.open_results(gait_run_columns(), gait_run_parameters(gait, plan_text));
  GaitRunLog log(results, [&ex] { return robot_true_x_m(ex); });
  auto log_cycle = [&log](const GaitCycle& c) { return log.on_cycle(c); };
  auto report = [&](const GaitSegmentReport& s) {
    const double x = log.on_segment(s);
    const double amount = s.segment.command == GaitCommand::stop ? s.segment.duration_s
                                                                  : s.segment.duration_s / gait.period_s;
    fmt::print(out, "{} {}: {:.0f} bus cycles/s{}\n", gait_command_name(s.segment.command), amount, s.cycle_rate_Hz,
               std::isnan(x) ? "" : fmt::format(", true x {:+.1f} mm", x * 1e3));
  };
  if (!plan.empty()) {
    streamer.run(plan, log_cycle, report);
  } else {
    fmt::print(out, "f = forwards, b = backwards, s = stop, q = quit (then Enter)\n");
    out.flush();
    auto key = [&](const GaitSegment& segment) { report(streamer.run(segment, log_cycle)); };
    for (std::string line; std::getline(keys, line);) {
      if (line == "q") break;
      if (line == "f") key({GaitCommand::forwards, gait.period_s});
      else if (line == "b") key({GaitCommand::backwards, gait.period_s});
      else if (line == "s") key({GaitCommand::stop, 0.5});
    }
  }
  log.finish(streamer.cycles());
  results.finish(RunStatus::complete);
  GaitControlRun run;
  run.segments = log.segments();
  run.segment_end_displacement_m = log.segment_end_displacement_m();
  run.bus_cycles = streamer.cycles();
  run.displacement_m = log.displacement_m();
  return run;
}

void check_gait_control(const GaitControlRun& run, Plausibility& p) {
  check_gait_directions(run.segments, run.segment_end_displacement_m, p);
}

}  // namespace dofbox

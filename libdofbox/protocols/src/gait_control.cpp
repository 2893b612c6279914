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
  ResultWriter& results = ex.open_results({{"time", "s"},
                                           {"command", ""},
                                           {"segment", ""},
                                           {"displacement", "m"},
                                           {"speed", "m_per_s"},
                                           {"cycle_rate", "Hz"}},
                                          ParameterSet{{"gait", gait.name},
                                                       {"plan", plan_text},
                                                       {"log_period_s", kGaitLogPeriod_s}});
  GaitControlRun run;
  const double x_start = robot_true_x_m(ex);
  // The log: a row every kGaitLogPeriod_s of bench time (and the first cycle of each
  // segment), with the displacement since the start, the speed over the last interval
  // and the bus cycles per second over it.
  struct LogPoint {
    double time_s{NAN};
    double displacement_m{NAN};
    std::size_t cycle{};
    std::size_t segment{static_cast<std::size_t>(-1)};
  } last;
  std::size_t segment_offset = 0;  // keys: each key runs its own one-segment plan
  auto log_cycle = [&](const GaitCycle& c) {
    const std::size_t segment = segment_offset + c.segment;
    const bool new_segment = segment != last.segment;
    if (!new_segment && c.end_time_s - last.time_s < kGaitLogPeriod_s) return true;
    const double x = robot_true_x_m(ex) - x_start;
    const double dt = c.end_time_s - last.time_s;
    const double speed = std::isfinite(dt) && dt > 0.0 ? (x - last.displacement_m) / dt : NAN;
    const double rate = std::isfinite(dt) && dt > 0.0 ? static_cast<double>(c.index - last.cycle) / dt : NAN;
    const double command = c.command == GaitCommand::forwards ? 1.0 : c.command == GaitCommand::backwards ? -1.0 : 0.0;
    results.append({c.end_time_s, command, static_cast<double>(segment), x, speed, rate});
    last = {c.end_time_s, x, c.index, segment};
    return true;
  };
  auto report = [&](const GaitSegmentReport& s) {
    const double x = robot_true_x_m(ex);
    run.segment_end_displacement_m.push_back(x - x_start);
    const double amount = s.segment.command == GaitCommand::stop ? s.segment.duration_s
                                                                  : s.segment.duration_s / gait.period_s;
    fmt::print(out, "{} {}: {:.0f} bus cycles/s{}\n", gait_command_name(s.segment.command), amount, s.cycle_rate_Hz,
               std::isnan(x) ? "" : fmt::format(", true x {:+.1f} mm", (x - x_start) * 1e3));
    run.segments.push_back(s);
  };
  if (!plan.empty()) {
    streamer.run(plan, log_cycle, report);
  } else {
    fmt::print(out, "f = forwards, b = backwards, s = stop, q = quit (then Enter)\n");
    out.flush();
    auto key = [&](const GaitSegment& segment) {
      report(streamer.run(segment, log_cycle));
      ++segment_offset;
    };
    for (std::string line; std::getline(keys, line);) {
      if (line == "q") break;
      if (line == "f") key({GaitCommand::forwards, gait.period_s});
      else if (line == "b") key({GaitCommand::backwards, gait.period_s});
      else if (line == "s") key({GaitCommand::stop, 0.5});
    }
  }
  run.bus_cycles = streamer.cycles();
  run.displacement_m = robot_true_x_m(ex) - x_start;
  results.set_result("displacement", run.displacement_m, "m");
  results.set_result("bus_cycles", static_cast<double>(run.bus_cycles), "");
  check_gait_control(run, results.plausibility());
  results.finish(RunStatus::complete);
  return run;
}

void check_gait_control(const GaitControlRun& run, Plausibility& p) {
  // Issue 10: the robot advanced in the commanded direction (simulated robot only: at a
  // bench nothing measures where it went).
  double forwards = 0.0, backwards = 0.0, before = 0.0;
  bool any_forwards = false, any_backwards = false;
  for (std::size_t i = 0; i < run.segments.size() && i < run.segment_end_displacement_m.size(); ++i) {
    const double end = run.segment_end_displacement_m[i];
    if (!std::isfinite(end)) return;
    const GaitCommand c = run.segments[i].segment.command;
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

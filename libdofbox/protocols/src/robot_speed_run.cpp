#include "dofbox/protocols/robot_speed_run.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/analysis/robot_odometry.hpp"
#include "dofbox/base/sample_statistics.hpp"
#include "dofbox/lab/gait_streaming.hpp"
#include "dofbox/protocols/gait_control.hpp"
#include "dofbox/robot/robot_kinematics.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/sim_robot/robot_geometry.hpp"

namespace dofbox {

double robot_speed_target_m(const RobotSpeedProtocol& protocol, bool quick) {
  return quick ? std::min(protocol.distance_m, 0.2) : std::max(protocol.distance_m, 0.5);
}

namespace {

GaitCommand reverse(GaitCommand c) {
  return c == GaitCommand::forwards ? GaitCommand::backwards : GaitCommand::forwards;
}

}  // namespace

RobotSpeedResult run_robot_speed(Exercise& ex, const RobotSpeedProtocol& protocol) {
  std::ostream& out = ex.out();
  const Gait& gait = ex.gait();
  const double T = gait.period_s;
  const double target = robot_speed_target_m(protocol, ex.quick());
  const int repetitions = protocol.repetitions;
  RobotBench* simulated = ex.simulated_robot();
  Clock& clock = ex.clock();
  GaitStreamer streamer(ex.bus(), clock, ex.modules(), gait);
  streamer.set_command_observer(ex.annotator());  // the video overlay (issue 11)
  streamer.set_pose_sink(ex.pose_sink());       // a real bench: the live view and video from encoder readings
  ResultWriter& results = ex.open_results(
      {{"run", ""}, {"time", "s"}, {"periods", ""}, {"true_x", "m"}, {"odometry_x", "m"}, {"true_y", "m"},
       {"heading_change", "rad"}},
      ParameterSet{{"gait", gait.name}, {"period_s", T}, {"repetitions", static_cast<double>(repetitions)},
                   {"speed_distance_m", target}});
  RobotSpeedResult r;
  r.odometry_displacement_m = NAN;
  r.true_displacement_m = NAN;
  std::vector<double>& rep = r.repetition_distances_m;

  if (simulated) {
    // One walk: put back at the start, one period of blend-in, then periods until
    // |along| >= target (and at least min_periods), then optionally as many reversed
    // (the way back, logged as `back_run`). Distances are along the walking direction:
    // the heading the robot has when the counted periods start (robot_geometry.hpp).
    struct Walk {
      double along_out, lateral_out, heading_change_out_rad, time_out_s, odo_dx_out;
      double along_end, time_s;
      int periods;
    };
    auto floor_pose = [&] {
      FloorPose pose;
      simulated->with_world([&](RobotWorld& w, std::vector<ModuleJointDrive*>&) { pose = robot_floor_pose(w); });
      return pose;
    };
    constexpr int kNoBackRun = -1;
    auto walk = [&](int run, GaitCommand command, int min_periods, int back_run, std::vector<double>* per_period) {
      simulated->restart(MjcfOptions{});
      streamer.program_joints();
      streamer.run({command, T});  // blend-in, not counted
      const FloorPose start = floor_pose();
      const double t0 = clock.now_s();
      RobotOdometry odometry(ex.robot());  // no-slip, from the joint angles read
      std::vector<double> q(streamer.positions_rad());
      double odo_x = odometry.update(q);
      const double odo_x0 = odo_x;
      WalkDisplacement now{};
      int periods = 0;
      double along_prev = 0.0;
      auto one_period = [&](GaitCommand c) {
        const double begin = clock.now_s();
        const double run_id = static_cast<double>(c == command ? run : back_run);
        streamer.run({c, T}, [&](const GaitCycle& cycle) {
          q.assign(cycle.positions_rad.begin(), cycle.positions_rad.end());
          odo_x = odometry.update(q);
          const WalkDisplacement d = walk_displacement(start, floor_pose());
          results.append({run_id, cycle.end_time_s - t0,
                          static_cast<double>(periods) + (cycle.end_time_s - begin) / T, d.along_m, odo_x - odo_x0,
                          d.lateral_m, d.heading_change_rad});
          return true;
        });
        ++periods;
        now = walk_displacement(start, floor_pose());
        results.append({run_id, clock.now_s() - t0, static_cast<double>(periods), now.along_m,
                        odo_x - odo_x0, now.lateral_m, now.heading_change_rad});
        if (per_period) per_period->push_back(now.along_m - along_prev);
        along_prev = now.along_m;
      };
      while ((periods < min_periods || std::abs(along_prev) < target) && periods < 400) one_period(command);
      Walk w{along_prev, now.lateral_m, now.heading_change_rad, clock.now_s() - t0, odo_x - odo_x0, 0, 0, periods};
      if (back_run != kNoBackRun) {
        for (int p = 0; p < w.periods; ++p) one_period(reverse(command));
      }
      w.along_end = along_prev;
      w.time_s = clock.now_s() - t0;
      return w;
    };
    // Back and forth is the forwards run walked back: the same number of periods
    // reversed from where it ended (run 2 in the log), as a student walks a robot out
    // and back. A walk of its own from the start would repeat the forwards run's
    // periods exactly (the simulation is deterministic): a quarter of the
    // exercise's physics for no new measurement (issue 13, the lab's time).
    // The repetitions are the run's first periods; two more extend the distance chart past
    // them (the 4.31 s wave's 12 periods walk ~94 cm, beyond the 50 cm the speed needs).
    std::vector<double> per_period;
    const Walk f = walk(0, GaitCommand::forwards, repetitions + 2, 2, &per_period);
    rep.assign(per_period.begin(), per_period.begin() + std::min<std::size_t>(per_period.size(), repetitions));
    double c = 0.0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(f.periods); ++i) r.distance_measured_m.push_back(c += per_period[i]);
    r.forward_distance_m = f.along_out;
    r.forward_time_s = f.time_out_s;
    r.forward_speed_m_per_s = f.along_out / f.time_out_s;
    r.forward_lateral_drift_m = f.lateral_out;
    r.forward_heading_change_deg = f.heading_change_out_rad * 180.0 / M_PI;
    r.odometry_displacement_m = f.odo_dx_out;
    r.true_displacement_m = f.along_out;
    r.round_trip_speed_m_per_s = (std::abs(f.along_out) + std::abs(f.along_end - f.along_out)) / f.time_s;
    r.round_trip_return_m = f.along_end;
    const Walk b = walk(1, GaitCommand::backwards, 1, kNoBackRun, nullptr);
    r.backward_distance_m = b.along_out;
    r.backward_time_s = b.time_out_s;
    r.backward_speed_m_per_s = b.along_out / b.time_out_s;
    r.backward_lateral_drift_m = b.lateral_out;
    r.backward_heading_change_deg = b.heading_change_out_rad * 180.0 / M_PI;
  } else {
    // At the bench: the same streaming, distances and times typed by the student. Each
    // reading goes into the summary as it is typed and each row into data.csv before the
    // next question (header comment: the bench rows), so a run that ends early - Ctrl-C,
    // end of input, a bus error, kill -9 - keeps what was measured.
    BenchOperator& op = ex.bench_operator();
    streamer.program_joints();
    const double t0 = clock.now_s();
    auto play = [&](GaitCommand command, double periods) { streamer.run({command, periods * T}); };
    auto row = [&](double run, double time_s, double periods, double x_m, double y_m, double heading_rad) {
      results.append({run, time_s, periods, x_m, NAN, y_m, heading_rad});
    };
    auto typed = [&](const char* name, const std::string& question, const char* unit, double si_per_unit,
                     const char* si_unit) {
      const double v = op.ask_number(question, unit) * si_per_unit;
      results.set_result(name, v, si_unit);
      return v;
    };
    constexpr double kDegToRad = M_PI / 180.0;
    op.instruct("Put the robot on the floor, a tape along its path; mark the rear of the robot.");
    op.wait_for_operator("start: one period to get going (not measured)");
    play(GaitCommand::forwards, 1.0);
    double along = 0.0;
    for (int i = 0; i < repetitions; ++i) {
      op.wait_for_operator(fmt::format("repetition {}: ready", i + 1));
      play(GaitCommand::forwards, 1.0);
      rep.push_back(op.ask_number(fmt::format("repetition {}: distance moved (one period) [cm]", i + 1), "cm") * 1e-2);
      along += rep.back();
      results.set_result("repetition_distances", rep, "m");
      row(kBenchRepetitionsRun, clock.now_s() - t0, static_cast<double>(i + 1), along, NAN, NAN);
    }
    double c = 0.0;
    for (double d : rep) r.distance_measured_m.push_back(c += d);
    const double m = sample_mean(rep);
    const int n = m > 0 ? static_cast<int>(std::ceil(target / m)) : 20;
    op.wait_for_operator("forward speed run: mark the start");
    play(GaitCommand::forwards, n);
    r.forward_distance_m = typed("forward_distance", "distance moved forwards [cm]", "cm", 1e-2, "m");
    r.forward_time_s = typed("forward_time", "time taken on the stopwatch [s]", "s", 1.0, "s");
    r.forward_speed_m_per_s = r.forward_distance_m / r.forward_time_s;
    r.forward_lateral_drift_m = typed("forward_lateral_drift",
                                      "sideways offset from the tape at the end, + to the robot's left [cm]", "cm",
                                      1e-2, "m");
    r.forward_heading_change_deg = typed("forward_heading_change",
                                         "turn of the robot against the tape, + to its left [deg]", "deg", 1.0, "deg");
    row(0, r.forward_time_s, n, r.forward_distance_m, r.forward_lateral_drift_m,
        r.forward_heading_change_deg * kDegToRad);
    op.wait_for_operator("backward speed run: mark the start");
    play(GaitCommand::backwards, n);
    r.backward_distance_m = -op.ask_number("distance moved backwards [cm, positive]", "cm") * 1e-2;
    results.set_result("backward_distance", r.backward_distance_m, "m");
    r.backward_time_s = typed("backward_time", "time taken on the stopwatch [s]", "s", 1.0, "s");
    r.backward_speed_m_per_s = r.backward_distance_m / r.backward_time_s;
    r.backward_lateral_drift_m = typed("backward_lateral_drift",
                                       "sideways offset from the tape at the end, + to the robot's left [cm]", "cm",
                                       1e-2, "m");
    r.backward_heading_change_deg = typed("backward_heading_change",
                                          "turn of the robot against the tape, + to its left [deg]", "deg", 1.0,
                                          "deg");
    row(1, r.backward_time_s, n, r.backward_distance_m, r.backward_lateral_drift_m,
        r.backward_heading_change_deg * kDegToRad);
    op.wait_for_operator("back and forth: mark the start");
    play(GaitCommand::forwards, n);
    play(GaitCommand::backwards, n);
    const double path = typed("round_trip_path", "path length travelled out and back [cm]", "cm", 1e-2, "m");
    const double round_trip_time_s = typed("round_trip_time", "time taken on the stopwatch [s]", "s", 1.0, "s");
    r.round_trip_speed_m_per_s = path / round_trip_time_s;
    r.round_trip_return_m =
        typed("round_trip_return", "distance from the start at the end, + forwards [cm]", "cm", 1e-2, "m");
    row(2, round_trip_time_s, 2.0 * n, r.round_trip_return_m, NAN, NAN);
  }

  const SampleStatistics steps = describe(rep);
  r.step_mean_m = steps.mean;
  r.step_sd_m = steps.sd;
  for (std::size_t i = 0; i < r.distance_measured_m.size(); ++i) {
    r.distance_commanded_m.push_back(static_cast<double>(i + 1) * r.step_mean_m);
  }
  fmt::print(out, "one movement sequence ({} s), {} repetitions: mean {:.1f} mm, sd {:.2f} mm (n-1)\n", T, rep.size(),
             r.step_mean_m * 1e3, r.step_sd_m * 1e3);
  fmt::print(out,
             "speed forwards {:+.1f} mm/s ({:+.0f} mm in {:.1f} s), backwards {:+.1f} mm/s ({:+.0f} mm in {:.1f} s)\n",
             r.forward_speed_m_per_s * 1e3, r.forward_distance_m * 1e3, r.forward_time_s,
             r.backward_speed_m_per_s * 1e3, r.backward_distance_m * 1e3, r.backward_time_s);
  fmt::print(out,
             "walking straight: forwards turned {:+.1f} deg, drifted {:+.0f} mm to the left; backwards turned "
             "{:+.1f} deg, drifted {:+.0f} mm\n",
             r.forward_heading_change_deg, r.forward_lateral_drift_m * 1e3, r.backward_heading_change_deg,
             r.backward_lateral_drift_m * 1e3);
  fmt::print(out, "back and forth: {:.1f} mm/s average, ends {:+.1f} mm from the start\n",
             r.round_trip_speed_m_per_s * 1e3, r.round_trip_return_m * 1e3);
  if (!r.distance_measured_m.empty()) {
    fmt::print(out, "after {} periods: measured {:.1f} mm, N x mean step {:.1f} mm (error {:+.1f} mm)\n",
               r.distance_measured_m.size(), r.distance_measured_m.back() * 1e3, r.distance_commanded_m.back() * 1e3,
               (r.distance_measured_m.back() - r.distance_commanded_m.back()) * 1e3);
  }
  if (simulated) {
    fmt::print(out, "odometry (joint angles over the bus, no slip): {:+.1f} mm, true {:+.1f} mm (ratio {:.2f})\n",
               r.odometry_displacement_m * 1e3, r.true_displacement_m * 1e3,
               r.odometry_displacement_m / r.true_displacement_m);
  }
  results.set_result("repetition_distances", rep, "m");
  results.set_result("repetition_count", static_cast<double>(rep.size()), "");
  results.set_result("step_mean", r.step_mean_m, "m");
  results.set_result("step_sd", r.step_sd_m, "m");
  results.set_result("distance_measured", r.distance_measured_m, "m");
  results.set_result("distance_commanded", r.distance_commanded_m, "m");
  results.set_result("forward_speed", r.forward_speed_m_per_s, "m_per_s");
  results.set_result("forward_distance", r.forward_distance_m, "m");
  results.set_result("forward_time", r.forward_time_s, "s");
  results.set_result("backward_speed", r.backward_speed_m_per_s, "m_per_s");
  results.set_result("backward_distance", r.backward_distance_m, "m");
  results.set_result("backward_time", r.backward_time_s, "s");
  results.set_result("round_trip_speed", r.round_trip_speed_m_per_s, "m_per_s");
  results.set_result("round_trip_return", r.round_trip_return_m, "m");
  results.set_result("forward_heading_change", r.forward_heading_change_deg, "deg");
  results.set_result("forward_lateral_drift", r.forward_lateral_drift_m, "m");
  results.set_result("backward_heading_change", r.backward_heading_change_deg, "deg");
  results.set_result("backward_lateral_drift", r.backward_lateral_drift_m, "m");
  if (simulated) {
    results.set_result("odometry_displacement", r.odometry_displacement_m, "m");
    results.set_result("true_displacement", r.true_displacement_m, "m");
    results.set_result("odometry_ratio", r.odometry_displacement_m / r.true_displacement_m, "");
  }
  check_robot_speed(r, results.plausibility());
  results.finish(RunStatus::complete);
  return r;
}

void check_robot_speed(const RobotSpeedResult& r, Plausibility& p) {
  p.check("advanced_forwards", r.forward_distance_m > 0.0 && r.forward_speed_m_per_s > 0.0,
          fmt::format("commanded forwards, the robot moved {:+.1f} mm ({:+.2f} mm/s) along its walking direction",
                      r.forward_distance_m * 1e3, r.forward_speed_m_per_s * 1e3));
  p.check("advanced_backwards", r.backward_distance_m < 0.0 && r.backward_speed_m_per_s < 0.0,
          fmt::format("commanded backwards, the robot moved {:+.1f} mm ({:+.2f} mm/s) along its walking direction",
                      r.backward_distance_m * 1e3, r.backward_speed_m_per_s * 1e3));
  p.check("step_forwards", r.step_mean_m > 0.0,
          fmt::format("one movement sequence forwards moved {:+.1f} mm on average", r.step_mean_m * 1e3));
  const bool repeatable = std::isfinite(r.step_sd_m) && r.step_mean_m > 0.0 &&
                          r.step_sd_m <= kStepSdFractionMax * r.step_mean_m;
  p.check("step_sd_fraction", repeatable,
          fmt::format("repetition sd {:.1f} mm on a mean of {:.1f} mm (at most {:.0f} % of the mean for one gait's "
                      "step)",
                      r.step_sd_m * 1e3, r.step_mean_m * 1e3, kStepSdFractionMax * 100));
  for (const auto& [run, turn] : {std::pair{"forwards", r.forward_heading_change_deg},
                                  std::pair{"backwards", r.backward_heading_change_deg}}) {
    p.within(fmt::format("heading_change_{}", run), turn, -kHeadingChangeMax_deg, kHeadingChangeMax_deg, "deg",
             fmt::format("the turn of the robot over the {} run (a straight walk turns by at most {:.0f} deg)", run,
                         kHeadingChangeMax_deg));
  }
}

}  // namespace dofbox

// Exercise 10 (handout 5.5.2.1): characteristics of the robot.
//   * average speed over >= 50 cm forwards, backwards, and back and forth;
//   * the distance of one movement sequence (one gait period), >= 10 repetitions:
//     mean and standard deviation (n - 1);
//   * distance against commanded: after N periods, measured against N x mean step;
//   * odometry from the joint angles assuming no slip against the true displacement.
// Without --port: the simulated robot, every joint a full simulated module
// (play_gait_with_modules), positions measured in MuJoCo (centre of mass, x).
// With --port: the gait is streamed over the bus (as exercise 9) and the student types
// the distances and times measured with a tape and a stopwatch (ask_number).
//
// Odometry model (joint angles only, no slip): the chain seen from the side is a
// polyline of 7 vertices: m1's free end, the hinges of m1..m5, m6's free end, 90 mm
// apart (the chain pitch; the free ends taken one pitch from the end hinges). Segment
// k turns by the sum of the joint angles q_0..q_(k-1) (every hinge about world +y).
// The polyline rests on the edge of its convex hull under its centre of mass (equal
// mass per segment, at the segment's middle); the two vertices of that edge are the
// stance feet. No slip: a stance foot that was on the floor at the previous tick keeps
// its x; the estimate is the centre of mass x of the polyline so placed. The boxes'
// thickness, friction and the feet sliding are ignored - what the comparison shows.
// (The sign of the bend, -sin above, is a constructor argument; with either sign the
// estimate stays within a few % of zero while the robot walks ~75 mm per period.)
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>

#include <fmt/format.h>

#include "dofbox/bench_connection.hpp"
#include "dofbox/bench_operator.hpp"
#include "dofbox/interrupt.hpp"
#include "dofbox/robot_bench.hpp"
#include "dofbox/robot_exercise.hpp"
#include "dofbox/robot_gait.hpp"

using namespace dofbox;

namespace {

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }
double sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

/// No-slip odometry of the planar chain (model in the header comment).
class ChainOdometry {
 public:
  ChainOdometry(double pitch_m, double sign) : pitch_(pitch_m), sign_(sign) {}
  /// Feeds the joint angles of joints 0..4 (m6's hinge moves no link); returns the
  /// estimated centre-of-mass x [m], starting at x0.
  double update(const std::vector<double>& q, double x0) {
    // Local polyline, segment k direction angle phi_k (rotation about +y: x -> (cos, -sin)).
    const std::size_t segments = 6;
    std::vector<Eigen::Vector2d> v(segments + 1);
    v[0] = {0.0, 0.0};
    double phi = 0.0;
    for (std::size_t k = 0; k < segments; ++k) {
      if (k > 0 && k - 1 < q.size()) phi += q[k - 1];
      v[k + 1] = v[k] + pitch_ * Eigen::Vector2d(std::cos(phi), -sign_ * std::sin(phi));
    }
    Eigen::Vector2d com = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < segments; ++k) com += 0.5 * (v[k] + v[k + 1]) / static_cast<double>(segments);
    // Support edge: a hull edge (i, j) with every vertex on one side, the COM between.
    std::size_t fi = 0, fj = 0;
    double best_angle = 0.0;
    bool found = false;
    for (std::size_t i = 0; i < v.size() && !found; ++i) {
      for (std::size_t j = i + 1; j < v.size() && !found; ++j) {
        const Eigen::Vector2d d = (v[j] - v[i]).normalized();
        const double ang = std::atan2(d.y(), d.x());  // rotate by -ang to make the edge horizontal
        auto rot = [&](const Eigen::Vector2d& p) {
          return Eigen::Vector2d(std::cos(-ang) * p.x() - std::sin(-ang) * p.y(),
                                 std::sin(-ang) * p.x() + std::cos(-ang) * p.y());
        };
        const Eigen::Vector2d a = rot(v[i]), b = rot(v[j]), c = rot(com);
        bool above = true;
        for (const auto& p : v) above = above && rot(p).y() >= a.y() - 1e-9;
        if (above && c.x() >= std::min(a.x(), b.x()) && c.x() <= std::max(a.x(), b.x())) {
          fi = i; fj = j; best_angle = ang; found = true;
        }
      }
    }
    if (!found) return last_com_x_;
    auto world_x = [&](const Eigen::Vector2d& p) { return std::cos(-best_angle) * p.x() - std::sin(-best_angle) * p.y(); };
    double shift;
    if (!started_) {
      shift = x0 - world_x(com);
      started_ = true;
    } else {
      // Anchor on a foot that was already down (it has not slipped); else on the new
      // foot where the previous pose had it.
      std::size_t anchor = fi;
      if (fj == foot_a_ || fj == foot_b_) anchor = fj;
      if (fi == foot_a_ || fi == foot_b_) anchor = fi;
      shift = previous_x_[anchor] - world_x(v[anchor]);
    }
    previous_x_.assign(v.size(), 0.0);
    for (std::size_t k = 0; k < v.size(); ++k) previous_x_[k] = world_x(v[k]) + shift;
    foot_a_ = fi;
    foot_b_ = fj;
    last_com_x_ = world_x(com) + shift;
    return last_com_x_;
  }

 private:
  double pitch_;
  double sign_;
  bool started_{false};
  std::size_t foot_a_{99}, foot_b_{99};
  std::vector<double> previous_x_;
  double last_com_x_{};
};

}  // namespace

int main(int argc, char** argv) {
  RobotExerciseCli cli("ex10_robot_speed", "Exercise 10: speed, repeatability and odometry of the robot");
  int repetitions = 10;
  double distance_m = 0.5;
  cli.app().add_option("--repetitions", repetitions, "movement sequences (gait periods) measured, >= 10")->check(CLI::Range(10, 1000));
  cli.app().add_option("--distance", distance_m, "distance of the speed runs [m], >= 0.5 (--quick: 0.2)");
  std::unique_ptr<BenchConnection> bench;
  std::vector<std::uint8_t> addresses;
  return run_robot_exercise(
      cli, argc, argv,
      [&] {
        const RobotExerciseOptions& o = cli.options();
        const ModuleParameters module = nominal_module_parameters();
        const RobotDescription robot = load_robot_description(o.robot);
        const Gait gait = load_gait(o.gait, robot);
        const double T = gait.period_s;
        const double target = o.quick ? std::min(distance_m, 0.2) : std::max(distance_m, 0.5);
        const bool simulated = o.port.empty();
        RobotResults results = open_robot_results(
            cli, simulated, {{"run", ""}, {"time", "s"}, {"periods", ""}, {"true_x", "m"}, {"odometry_x", "m"}},
            ParameterSet{{"gait", gait.name}, {"period_s", T}, {"repetitions", static_cast<double>(repetitions)},
                         {"speed_distance_m", target}});

        std::vector<double> rep;              // distance of each repetition [m]
        std::vector<double> cum_measured;     // after N periods [m]
        double forward_speed = NAN, backward_speed = NAN, round_trip_speed = NAN, round_trip_return = NAN;
        double forward_distance = NAN, backward_distance = NAN, forward_time = NAN, backward_time = NAN;
        double odo_final = NAN, true_final = NAN;

        if (simulated) {
          // One walk of the simulated robot: `direction`, periods until |dx| >= target
          // (and at least min_periods), then optionally reversed for as many periods.
          // Run 0 forwards, 1 backwards, 2 back and forth.
          auto walk = [&](int run, GaitDirection direction, int min_periods, bool back_and_forth,
                          std::vector<double>* per_period) {
            RobotBenchOptions options;
            options.seed = o.seed;
            ModuleDrivenWorld w = make_module_driven_world(robot, module, options);
            auto playback = play_gait_with_modules(w, gait, direction, RobotModuleGains{}, T);
            RobotWorld& world = *w.world;
            const std::size_t nj = world.joint_count();
            double pitch = (joint_anchor_m(world, 1) - joint_anchor_m(world, 0)).norm();
            if (!(pitch > 0.01)) pitch = 0.09;  // anchors not computed yet: the chain pitch
            world.step_for(T);  // blend-in period, not counted
            const double x0 = world.centre_of_mass_m().x();
            const double t0 = world.time_s();
            ChainOdometry odo(pitch, 1.0);
            std::vector<double> q(nj);
            auto joints = [&] {
              for (std::size_t j = 0; j < nj; ++j) q[j] = world.joint_angle_rad(j);
              return q;
            };
            odo.update(joints(), x0);
            const auto ticks_per_period = static_cast<long>(std::lround(T / module.tick_period_s()));
            double x_prev = x0, odo_x = x0;
            int periods = 0;
            int out_periods = 0;
            auto one_period = [&] {
              for (long k = 0; k < ticks_per_period; ++k) {
                if (k % 64 == 0) check_interrupt();
                for (int s = 0; s < world.steps_per_tick(); ++s) world.step();
                odo_x = odo.update(joints(), x0);
                if ((k + 1) % 8 == 0)
                  results->append({static_cast<double>(run), world.time_s() - t0,
                                   static_cast<double>(periods) + static_cast<double>(k + 1) / static_cast<double>(ticks_per_period),
                                   world.centre_of_mass_m().x() - x0, odo_x - x0});
              }
              ++periods;
              const double x = world.centre_of_mass_m().x();
              if (per_period) per_period->push_back(x - x_prev);
              x_prev = x;
            };
            while ((periods < min_periods || std::abs(x_prev - x0) < target) && periods < 400) one_period();
            out_periods = periods;
            const double out_dx = x_prev - x0;
            if (back_and_forth) {
              playback->direction = direction == GaitDirection::forwards ? GaitDirection::backwards : GaitDirection::forwards;
              for (int p = 0; p < out_periods; ++p) one_period();
            }
            struct Walk { double dx_out, dx_end, time_s, odo_dx; int periods; };
            return Walk{out_dx, x_prev - x0, world.time_s() - t0, odo_x - x0, out_periods};
          };
          std::vector<double> per_period;
          const auto f = walk(0, GaitDirection::forwards, repetitions + (o.quick ? 4 : 10), false, &per_period);
          rep.assign(per_period.begin(), per_period.begin() + repetitions);
          double c = 0.0;
          for (double d : per_period) cum_measured.push_back(c += d);
          forward_distance = f.dx_end;
          forward_time = f.time_s;
          forward_speed = f.dx_end / f.time_s;
          odo_final = f.odo_dx;
          true_final = f.dx_end;
          const auto b = walk(1, GaitDirection::backwards, 1, false, nullptr);
          backward_distance = b.dx_end;
          backward_time = b.time_s;
          backward_speed = b.dx_end / b.time_s;
          const auto r = walk(2, GaitDirection::forwards, 1, true, nullptr);
          round_trip_speed = (std::abs(r.dx_out) + std::abs(r.dx_end - r.dx_out)) / r.time_s;
          round_trip_return = r.dx_end;
        } else {
          // At the bench: the gait streamed over the bus, distances and times typed.
          BenchOptions bo;
          bo.port = o.port;
          bo.seed = o.seed;
          bench = std::make_unique<BenchConnection>(bo);
          ModuleBus& bus = bench->bus();
          Clock& clock = bench->clock();
          PersonOperator op(std::cin, std::cout, o.yes);
          for (const RobotModule& m : robot.modules) addresses.push_back(static_cast<std::uint8_t>(m.i2c_address));
          program_robot_gains(bus, addresses);
          const RegisterInfo* sp = bus.map().find("position_setpoint");
          auto play = [&](GaitDirection dir, double periods) {
            const double t0 = clock.now_s();
            while (clock.now_s() - t0 < periods * T) {
              check_interrupt();
              const double gt = clock.now_s() - t0;
              const double blend = std::min(1.0, gt / T);
              const auto a = gait.angles_rad(gt, dir);
              std::vector<CycleWrite> writes;
              for (std::size_t j = 0; j < addresses.size(); ++j) writes.push_back({addresses[j], sp, sp->from_si(blend * a[j])});
              bus.cycle(writes, {});
            }
          };
          op.instruct("Put the robot on the floor, a tape along its path; mark the rear of the robot.");
          for (int i = 0; i < repetitions; ++i) {
            op.wait_for_operator(fmt::format("repetition {}: ready", i + 1));
            play(GaitDirection::forwards, 1.0);
            rep.push_back(op.ask_number(fmt::format("repetition {}: distance moved (one period) [cm]", i + 1), "cm") * 1e-2);
          }
          double c = 0.0;
          for (double d : rep) cum_measured.push_back(c += d);
          const double m = mean(rep);
          const int n = m > 0 ? static_cast<int>(std::ceil(target / m)) : 20;
          op.wait_for_operator("forward speed run: mark the start");
          play(GaitDirection::forwards, n);
          forward_distance = op.ask_number("distance moved forwards [cm]", "cm") * 1e-2;
          forward_time = op.ask_number("time taken on the stopwatch [s]", "s");
          forward_speed = forward_distance / forward_time;
          op.wait_for_operator("backward speed run: mark the start");
          play(GaitDirection::backwards, n);
          backward_distance = -op.ask_number("distance moved backwards [cm, positive]", "cm") * 1e-2;
          backward_time = op.ask_number("time taken on the stopwatch [s]", "s");
          backward_speed = backward_distance / backward_time;
          op.wait_for_operator("back and forth: mark the start");
          play(GaitDirection::forwards, n);
          play(GaitDirection::backwards, n);
          const double path = op.ask_number("path length travelled out and back [cm]", "cm") * 1e-2;
          round_trip_speed = path / op.ask_number("time taken on the stopwatch [s]", "s");
          round_trip_return = op.ask_number("distance from the start at the end, + forwards [cm]", "cm") * 1e-2;
        }

        const double step_mean = mean(rep), step_sd = sd(rep);
        std::vector<double> commanded;
        for (std::size_t i = 0; i < cum_measured.size(); ++i) commanded.push_back(static_cast<double>(i + 1) * step_mean);
        std::cout << fmt::format("one movement sequence ({} s), {} repetitions: mean {:.1f} mm, sd {:.2f} mm (n-1)\n", T,
                                 rep.size(), step_mean * 1e3, step_sd * 1e3);
        std::cout << fmt::format("speed forwards {:+.1f} mm/s ({:+.0f} mm in {:.1f} s), backwards {:+.1f} mm/s "
                                 "({:+.0f} mm in {:.1f} s)\n", forward_speed * 1e3, forward_distance * 1e3, forward_time,
                                 backward_speed * 1e3, backward_distance * 1e3, backward_time);
        std::cout << fmt::format("back and forth: {:.1f} mm/s average, ends {:+.1f} mm from the start\n",
                                 round_trip_speed * 1e3, round_trip_return * 1e3);
        if (!cum_measured.empty())
          std::cout << fmt::format("after {} periods: measured {:.1f} mm, N x mean step {:.1f} mm (error {:+.1f} mm)\n",
                                   cum_measured.size(), cum_measured.back() * 1e3, commanded.back() * 1e3,
                                   (cum_measured.back() - commanded.back()) * 1e3);
        if (simulated)
          std::cout << fmt::format("odometry (joint angles, no slip): {:+.1f} mm, true {:+.1f} mm (ratio {:.2f})\n",
                                   odo_final * 1e3, true_final * 1e3, odo_final / true_final);
        results->set_result("repetition_distances", rep, "m");
        results->set_result("repetition_count", static_cast<double>(rep.size()), "");
        results->set_result("step_mean", step_mean, "m");
        results->set_result("step_sd", step_sd, "m");
        results->set_result("distance_measured", cum_measured, "m");
        results->set_result("distance_commanded", commanded, "m");
        results->set_result("forward_speed", forward_speed, "m_per_s");
        results->set_result("forward_distance", forward_distance, "m");
        results->set_result("forward_time", forward_time, "s");
        results->set_result("backward_speed", backward_speed, "m_per_s");
        results->set_result("backward_distance", backward_distance, "m");
        results->set_result("backward_time", backward_time, "s");
        results->set_result("round_trip_speed", round_trip_speed, "m_per_s");
        results->set_result("round_trip_return", round_trip_return, "m");
        if (simulated) {
          results->set_result("odometry_displacement", odo_final, "m");
          results->set_result("true_displacement", true_final, "m");
          results->set_result("odometry_ratio", odo_final / true_final, "");
        }
        results->finish(RunStatus::complete);
      },
      [&] {
        if (bench && !addresses.empty()) bench->bus().stop_all(addresses);
      });
}

// Exercise 11 (handout 5.5.3.1): the heaviest load the robot can push. A box (payload,
// convex mesh, robot_mjcf.hpp) rests on the floor just in front of the robot's head;
// the robot walks forwards for a fixed number of gait periods; the payload mass is
// increased until its displacement over those periods falls below a threshold ("can no
// longer move it"), then bisected between the last mass moved and the first not moved.
//
// Contact force: the robot-on-payload contact force along x, time-averaged over the
// ticks in contact, and its 95th percentile (the pushes at the peaks of the gait).
//
// Equation: the payload slides once the push exceeds its floor friction,
//     F_push > mu_payload m_payload g   =>   m_max = F_push_max / (mu_payload g),
// with F_push_max the largest push the robot can deliver: measured as the 95th
// percentile of the contact force against the heaviest (stalled) payload, where the
// robot's feet slip instead. Upper bound: the robot cannot push harder than the floor
// friction of its whole weight, F_push_max <= mu_robot m_robot g, so
// m_max <= m_robot mu_robot / mu_payload.
// Without --port: the simulated robot with the full module drives, measured in MuJoCo.
// With --port: the student puts each mass in front of the robot and types the distance
// it was pushed (tape, cm); no contact force then.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "dofbox/module_load.hpp"
#include "dofbox/bench_connection.hpp"
#include "dofbox/bench_operator.hpp"
#include "dofbox/interrupt.hpp"
#include "dofbox/robot_bench.hpp"
#include "dofbox/robot_exercise.hpp"
#include "dofbox/robot_gait.hpp"

using namespace dofbox;

int main(int argc, char** argv) {
  RobotExerciseCli cli("ex11_max_mass", "Exercise 11: maximum mass the robot can push");
  double threshold_m = 0.01;
  double friction = 0.6;
  cli.app().add_option("--threshold", threshold_m, "payload displacement below which it counts as not moved [m]");
  cli.app().add_option("--payload-friction", friction, "sliding friction of the payload (simulation)");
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
        const int periods = o.quick ? 3 : 5;
        const double g = kGravity_m_s2;
        const bool simulated = o.port.empty();
        const MjcfOptions base_mjcf;
        const double m_robot = robot_mass_kg(robot, module, base_mjcf);
        const double mu_robot = base_mjcf.floor_friction;
        RobotResults results = open_robot_results(
            cli, simulated,
            {{"mass", "kg"}, {"payload_displacement", "m"}, {"moved", ""}, {"contact_force_mean", "N"},
             {"contact_force_p95", "N"}, {"contact_fraction", ""}, {"contact_force_z_mean", "N"}},
            ParameterSet{{"gait", gait.name}, {"periods", static_cast<double>(periods)}, {"threshold_m", threshold_m},
                         {"payload_friction", friction}, {"robot_mass_kg", m_robot}, {"robot_friction", mu_robot}});

        struct Trial { double mass, dx, f_mean, f_p95, contact; bool moved; double fz_mean; };
        std::vector<Trial> trials;
        std::function<Trial(double)> trial;
        if (simulated) {
          // The head of the robot in its zero pose: where the payload goes.
          double head_x = -1e9;
          {
            RobotWorld w(robot, module, base_mjcf);
            for (std::size_t j = 0; j < w.joint_count(); ++j)
              for (const auto& c : module_box_corners_m(w, j)) head_x = std::max(head_x, c.x());
          }
          trial = [&, head_x](double mass) {
            RobotBenchOptions options;
            options.seed = o.seed;
            PayloadOptions p;
            p.mass_kg = mass;
            p.size_m = {0.08, 0.15, 0.08};
            p.centre_xy_m = {head_x + 0.5 * p.size_m.x() + 0.003, 0.0225};
            p.friction = friction;
            options.mjcf.payload = p;
            ModuleDrivenWorld w = make_module_driven_world(robot, module, options);
            play_gait_with_modules(w, gait, GaitDirection::forwards, RobotModuleGains{}, T);
            RobotWorld& world = *w.world;
            const double x0 = world.payload_position_m().x();
            const auto ticks = static_cast<long>(std::lround((periods + 1) * T / module.tick_period_s()));
            std::vector<double> f;
            double fz = 0.0;
            for (long k = 0; k < ticks; ++k) {
              if (k % 64 == 0) check_interrupt();
              for (int s = 0; s < world.steps_per_tick(); ++s) world.step();
              const Eigen::Vector3d F = world.contact_force_robot_on_payload_N();
              if (F.norm() > 1e-6) {
                f.push_back(F.x());
                fz += F.z();
              }
            }
            const double dx = world.payload_position_m().x() - x0;
            double mean = 0.0, p95 = 0.0;
            if (!f.empty()) {
              for (double v : f) mean += v;
              mean /= static_cast<double>(f.size());
              std::sort(f.begin(), f.end());
              p95 = f[f.size() * 95 / 100];
            }
            return Trial{mass, dx, mean, p95, static_cast<double>(f.size()) / static_cast<double>(ticks), dx >= threshold_m,
                         f.empty() ? 0.0 : fz / static_cast<double>(f.size())};
          };
        } else {
          BenchOptions bo;
          bo.port = o.port;
          bo.seed = o.seed;
          bench = std::make_unique<BenchConnection>(bo);
          ModuleBus& bus = bench->bus();
          Clock& clock = bench->clock();
          for (const RobotModule& m : robot.modules) addresses.push_back(static_cast<std::uint8_t>(m.i2c_address));
          program_robot_gains(bus, addresses);
          const RegisterInfo* sp = bus.map().find("position_setpoint");
          static PersonOperator op(std::cin, std::cout, o.yes);
          trial = [&, sp](double mass) {
            op.instruct(fmt::format("Put a {:.0f} g mass in front of the robot's head, touching it; mark its position.", mass * 1e3));
            op.wait_for_operator("mass placed");
            const double t0 = clock.now_s();
            while (clock.now_s() - t0 < (periods + 1) * T) {
              check_interrupt();
              const double gt = clock.now_s() - t0;
              const auto a = gait.angles_rad(gt, GaitDirection::forwards);
              std::vector<CycleWrite> writes;
              for (std::size_t j = 0; j < addresses.size(); ++j)
                writes.push_back({addresses[j], sp, sp->from_si(std::min(1.0, gt / T) * a[j])});
              bus.cycle(writes, {});
            }
            const double dx = op.ask_number("distance the mass was pushed [cm]", "cm") * 1e-2;
            return Trial{mass, dx, NAN, NAN, NAN, dx >= threshold_m, NAN};
          };
        }

        const std::vector<double> sweep = o.quick ? std::vector<double>{0.2, 0.5, 1.0, 2.0, 3.0}
                                                  : std::vector<double>{0.2, 0.4, 0.6, 0.8, 1.0, 1.3, 1.6, 2.0, 2.5, 3.0};
        auto run = [&](double mass) {
          const Trial t = trial(mass);
          std::cout << fmt::format("payload {:6.0f} g: pushed {:+6.1f} mm ({}), contact force mean {:.2f} N, "
                                   "p95 {:.2f} N, vertical {:+.2f} N, in contact {:.0f} %\n", mass * 1e3, t.dx * 1e3,
                                   t.moved ? "moved" : "NOT moved", t.f_mean, t.f_p95, t.fz_mean, t.contact * 100);
          results->append({t.mass, t.dx, t.moved ? 1.0 : 0.0, t.f_mean, t.f_p95, t.contact, t.fz_mean});
          trials.push_back(t);
          return t;
        };
        double lo = NAN, hi = NAN;
        for (double m : sweep) {
          if (run(m).moved) lo = m;
          else { hi = m; break; }
        }
        if (!std::isnan(lo) && !std::isnan(hi)) {
          for (int i = 0; i < (o.quick ? 3 : 5); ++i) {
            const double mid = 0.5 * (lo + hi);
            if (run(mid).moved) lo = mid;
            else hi = mid;
          }
        }
        const double m_max = std::isnan(lo) ? 0.0 : lo;
        // The robot's largest push: against the heaviest payload tried that did not move.
        double f_push = NAN, f_light = NAN;
        const Trial* stalled = nullptr;
        for (const Trial& t : trials)
          if (!t.moved && (!stalled || t.mass > stalled->mass)) stalled = &t;
        if (stalled) f_push = stalled->f_p95;
        if (!trials.empty()) f_light = trials.front().f_mean;
        const double m_eq = f_push / (friction * g);
        const double m_bound = m_robot * mu_robot / friction;
        const double tolerance = 0.35;
        std::cout << fmt::format("maximum mass moved: {:.0f} g (first not moved: {:.0f} g)\n", m_max * 1e3, hi * 1e3);
        std::cout << fmt::format("contact force at {:.0f} g: {:.2f} N time-averaged over contact\n",
                                 trials.empty() ? 0.0 : trials.front().mass * 1e3, f_light);
        std::cout << fmt::format("equation: m_max = F_push_max / (mu_payload g) = {:.2f} N / ({:.2f} x {:.2f}) = {:.0f} g "
                                 "(tolerance +/- {:.0f} %): measured/equation = {:.2f}\n", f_push, friction, g, m_eq * 1e3,
                                 tolerance * 100, m_max / m_eq);
        std::cout << fmt::format("upper bound: m_robot mu_robot / mu_payload = {:.0f} g\n", m_bound * 1e3);
        results->set_result("max_mass", m_max, "kg");
        results->set_result("first_unmoved_mass", hi, "kg");
        results->set_result("contact_force_light", f_light, "N");
        results->set_result("push_force_max", f_push, "N");
        results->set_result("equation_mass", m_eq, "kg");
        results->set_result("equation_tolerance", tolerance, "");
        results->set_result("friction_bound_mass", m_bound, "kg");
        results->set_result("robot_mass", m_robot, "kg");
        results->finish(RunStatus::complete);
      },
      [&] {
        if (bench && !addresses.empty()) bench->bus().stop_all(addresses);
      });
}

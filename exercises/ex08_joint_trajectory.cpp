// Exercise 8 (handout 5.5.1.3): a trajectory in joint space. The gait is a set of
// keyframes (data/gaits/*.toml) interpolated with a periodic cubic (robot_gait.hpp);
// this program checks it against the module's limits and records the movement
// sequence forwards and backwards:
//   * angles within +/- 90 deg (handout 3.2.1);
//   * commanded joint speeds below the no-load output speed U_supply / (k_M r);
//   * joint torques from inverse dynamics (mj_inverse on the simulated robot's state,
//     contacts included, the acceleration of each tick's first physics step) below ~1 N m;
// and plays it on the simulated robot (every joint a full simulated module) to record
// the commanded and reached angles and the module positions for the stick figures
// (scripts/plot_ex08.py).
#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/interrupt.hpp"
#include "dofbox/robot_bench.hpp"
#include "dofbox/robot_exercise.hpp"
#include "dofbox/robot_gait.hpp"

using namespace dofbox;

int main(int argc, char** argv) {
  RobotExerciseCli cli("ex08_joint_trajectory", "Exercise 8: gait trajectory in joint space (limits, inverse dynamics)");
  return run_robot_exercise(cli, argc, argv, [&] {
    const RobotExerciseOptions& o = cli.options();
    const ModuleParameters module = nominal_module_parameters();
    const RobotDescription robot = load_robot_description(o.robot);
    const Gait gait = load_gait(o.gait, robot);
    const std::size_t n = robot.modules.size();
    const double range = module.mechanics.range_rad;
    const double max_speed = module.bridge.supply_voltage_V / module.motor.torque_constant_Nm_per_A / module.reducer.ratio;
    const double torque_limit = 1.0;
    const double periods = o.quick ? 1.0 : 3.0;
    const double blend_s = gait.period_s;

    std::vector<CsvColumn> columns{{"direction", ""}, {"time", "s"}, {"phase", ""}};
    for (std::size_t j = 0; j < n; ++j) {
      const std::string& m = robot.modules[j].name;
      columns.push_back({m + "_cmd", "rad"});
      columns.push_back({m + "_cmd_speed", "rad_per_s"});
      columns.push_back({m + "_angle", "rad"});
      columns.push_back({m + "_torque_id", "Nm"});
      columns.push_back({m + "_torque_shaft", "Nm"});
    }
    for (std::size_t j = 0; j < n; ++j) {
      const std::string& m = robot.modules[j].name;
      for (const char* e : {"a", "b"})
        for (const char* c : {"x", "z"}) columns.push_back({fmt::format("{}_{}{}", m, c, e), "m"});
    }
    RobotResults results = open_robot_results(
        cli, true, columns,
        ParameterSet{{"gait", gait.name}, {"period_s", gait.period_s}, {"range_rad", range},
                     {"max_speed_rad_per_s", max_speed}, {"torque_limit_Nm", torque_limit},
                     {"interpolation", std::string(gait.interpolation == GaitInterpolation::cubic ? "cubic" : "linear")}});

    // The planned trajectory alone: angles and speeds at 1 ms over a period.
    double max_angle = 0.0, max_cmd_speed = 0.0;
    for (double t = 0.0; t < gait.period_s; t += 1e-3) {
      const auto a0 = gait.angles_rad(t);
      const auto a1 = gait.angles_rad(t + 1e-3);
      for (std::size_t j = 0; j < n; ++j) {
        max_angle = std::max(max_angle, std::abs(a0[j]));
        max_cmd_speed = std::max(max_cmd_speed, std::abs(a1[j] - a0[j]) / 1e-3);
      }
    }
    std::cout << fmt::format("planned: max |angle| {:.1f} deg (limit {:.0f}), max |speed| {:.2f} rad/s (limit {:.2f})\n",
                             max_angle * 180 / M_PI, range * 180 / M_PI, max_cmd_speed, max_speed);

    double max_id_torque = 0.0, max_shaft_torque = 0.0, max_error = 0.0;
    std::vector<double> displacement;
    std::vector<double> all_id_torques;
    for (int dir = 0; dir < 2; ++dir) {
      const GaitDirection direction = dir == 0 ? GaitDirection::forwards : GaitDirection::backwards;
      RobotBenchOptions options;
      options.seed = o.seed;
      ModuleDrivenWorld w = make_module_driven_world(robot, module, options);
      auto playback = play_gait_with_modules(w, gait, direction, RobotModuleGains{}, blend_s);
      RobotWorld& world = *w.world;
      const mjModel& m = world.model();
      mjData* scratch = mj_makeData(&m);
      const double h = module.tick_period_s();
      world.step_for(blend_s);
      const double x0 = world.centre_of_mass_m().x();
      const auto ticks = static_cast<long>(std::lround(periods * gait.period_s / h));
      for (long k = 0; k <= ticks; ++k) {
        if (k % 64 == 0) check_interrupt();
        const double gait_t = playback->gait_time_s - h;  // setpoint written at this tick
        const auto cmd = gait.angles_rad(gait_t, direction);
        const auto cmd_next = gait.angles_rad(gait_t + 1e-3, direction);
        // Inverse dynamics of the step that starts now: the state before it, the
        // acceleration the step made (Euler: qvel' = qvel + dt qacc), contacts included.
        mj_copyData(scratch, &m, &world.data());
        world.step();
        const mjData& d = world.data();
        for (int i = 0; i < m.nv; ++i) scratch->qacc[i] = (d.qvel[i] - scratch->qvel[i]) / m.opt.timestep;
        mj_inverse(&m, scratch);
        std::vector<double> row{static_cast<double>(dir), world.time_s() - blend_s,
                                std::fmod(gait_t / gait.period_s, 1.0)};
        for (std::size_t j = 0; j < n; ++j) {
          const int jid = mj_name2id(&m, mjOBJ_JOINT, robot.modules[j].name.c_str());
          const double tau_id = scratch->qfrc_inverse[m.jnt_dofadr[jid]];
          const double speed = (cmd_next[j] - cmd[j]) / 1e-3;
          row.insert(row.end(), {cmd[j], speed, world.joint_angle_rad(j), tau_id, w.modules[j]->shaft_torque_Nm()});
          max_id_torque = std::max(max_id_torque, std::abs(tau_id));
          all_id_torques.push_back(std::abs(tau_id));
          max_shaft_torque = std::max(max_shaft_torque, std::abs(w.modules[j]->shaft_torque_Nm()));
          max_error = std::max(max_error, std::abs(cmd[j] - world.joint_angle_rad(j)));
        }
        for (std::size_t j = 0; j < n; ++j) {
          const auto c = module_box_corners_m(world, j);
          // Box corners 0..3 are at -z of the box frame, 4..7 at +z: the module's two ends.
          const Eigen::Vector3d a = 0.25 * (c[0] + c[1] + c[2] + c[3]);
          const Eigen::Vector3d b = 0.25 * (c[4] + c[5] + c[6] + c[7]);
          row.insert(row.end(), {a.x(), a.z(), b.x(), b.z()});
        }
        results->append(row);
        for (int s = 1; s < world.steps_per_tick(); ++s) world.step();
      }
      displacement.push_back(world.centre_of_mass_m().x() - x0);
      mj_deleteData(scratch);
    }
    const bool angles_ok = max_angle <= range;
    const bool speed_ok = max_cmd_speed <= max_speed;
    // Contact impacts make single-step spikes; the check uses the 99th percentile.
    std::sort(all_id_torques.begin(), all_id_torques.end());
    const double p99 = all_id_torques.empty() ? 0.0 : all_id_torques[all_id_torques.size() * 99 / 100];
    const bool torque_ok = p99 <= torque_limit;
    std::cout << fmt::format("inverse dynamics: |joint torque| 99th percentile {:.3f} N m, peak {:.3f} N m (limit {:.1f}); "
                             "shaft torque peak {:.3f} N m\n", p99, max_id_torque, torque_limit, max_shaft_torque);
    std::cout << fmt::format("tracking: max |command - angle| {:.1f} deg\n", max_error * 180 / M_PI);
    std::cout << fmt::format("moved {:+.1f} mm forwards, {:+.1f} mm backwards over {:.0f} period(s)\n",
                             displacement[0] * 1e3, displacement[1] * 1e3, periods);
    std::cout << fmt::format("within limits: angles {}, speeds {}, torques {}\n", angles_ok ? "yes" : "NO",
                             speed_ok ? "yes" : "NO", torque_ok ? "yes" : "NO");
    results->set_result("max_angle", max_angle, "rad");
    results->set_result("max_command_speed", max_cmd_speed, "rad_per_s");
    results->set_result("max_inverse_dynamics_torque", max_id_torque, "Nm");
    results->set_result("p99_inverse_dynamics_torque", p99, "Nm");
    results->set_result("max_shaft_torque", max_shaft_torque, "Nm");
    results->set_result("max_tracking_error", max_error, "rad");
    results->set_result("displacement_forwards", displacement[0], "m");
    results->set_result("displacement_backwards", displacement[1], "m");
    results->set_result("within_limits", (angles_ok && speed_ok && torque_ok) ? 1.0 : 0.0, "");
    results->finish(RunStatus::complete);
  });
}

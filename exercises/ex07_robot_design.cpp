// Exercise 7 (handout 5.5.1.1): design a robot that moves forwards and backwards and
// can push an object with 1 N. Validates a design file (data/robots/*.toml), reports
// its mass, centre of gravity, joint count and footprint, and the static torque each
// joint needs in a few poses against the module's ~1 N m (handout 3.2.1):
//   * cantilever: the torque to hold the lighter side of the joint (the part beyond it
//     or the part before it) lifted against gravity, the other side resting;
//   * on the floor: the torque the simulated modules (ModuleJointDrive) settle at
//     while holding the pose on the floor (contacts carry part of the weight).
// Writes the module box corners of every pose (data.csv) for the side and top views
// (scripts/plot_ex07.py) and the MJCF of the design (robot.xml).
#include <cmath>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/module_load.hpp"
#include "dofbox/interrupt.hpp"
#include "dofbox/robot_bench.hpp"
#include "dofbox/robot_exercise.hpp"
#include "dofbox/robot_gait.hpp"

using namespace dofbox;

namespace {

constexpr double kTorqueLimit_Nm = 1.0;  // handout 3.2.1

// Gravity torque about module k's joint of the robot bodies on one side [N m]: the
// torque the joint must supply to hold that side still (sign: about the joint axis).
double hold_torque(const RobotWorld& world, std::size_t k, bool distal) {
  const mjModel& m = world.model();
  const mjData& d = world.data();
  const std::string& name = world.robot().modules[k].name;
  const int j = mj_name2id(&m, mjOBJ_JOINT, name.c_str());
  const int jbody = m.jnt_bodyid[j];
  const Eigen::Vector3d anchor(d.xanchor[3 * j], d.xanchor[3 * j + 1], d.xanchor[3 * j + 2]);
  const Eigen::Vector3d axis(d.xaxis[3 * j], d.xaxis[3 * j + 1], d.xaxis[3 * j + 2]);
  const int payload = mj_name2id(&m, mjOBJ_BODY, "payload");
  double tau = 0.0;
  for (int b = 1; b < m.nbody; ++b) {
    if (b == payload) continue;
    bool below = false;  // b in the subtree of the joint's body
    for (int p = b; p > 0; p = m.body_parentid[p]) {
      if (p == jbody) { below = true; break; }
    }
    if (below != distal) continue;
    const Eigen::Vector3d r = Eigen::Vector3d(d.xipos[3 * b], d.xipos[3 * b + 1], d.xipos[3 * b + 2]) - anchor;
    const Eigen::Vector3d f(0.0, 0.0, -m.body_mass[b] * kGravity_m_s2);
    tau += axis.dot(r.cross(f));
  }
  return -tau;  // the joint supplies the opposite of gravity's torque
}

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Convex hull (monotone chain) of points in the plane.
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](auto& a, auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 1e-12) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 1e-12) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double area(const std::vector<Eigen::Vector2d>& h) {
  double a = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& p = h[i];
    const auto& q = h[(i + 1) % h.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * std::abs(a);
}

bool inside(const std::vector<Eigen::Vector2d>& h, const Eigen::Vector2d& p) {
  if (h.size() < 3) return false;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (cross2(h[i], h[(i + 1) % h.size()], p) < 0.0) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  RobotExerciseCli cli("ex07_robot_design", "Exercise 7: robot design (mass, centre of gravity, footprint, static torques)");
  return run_robot_exercise(cli, argc, argv, [&] {
    const RobotExerciseOptions& o = cli.options();
    const ModuleParameters module = nominal_module_parameters();
    const RobotDescription robot = load_robot_description(o.robot);  // validates
    std::cout << fmt::format("design {} ({}): {} modules, valid\n", robot.name, o.robot.string(), robot.modules.size());

    // Poses: the zero pose, then the gait's keyframes when the gait is for this robot,
    // else every joint at +/-30 deg.
    std::vector<std::vector<double>> poses{std::vector<double>(robot.modules.size(), 0.0)};
    std::vector<std::string> pose_names{"zero"};
    bool gait_used = false;
    try {
      const Gait gait = load_gait(o.gait, robot);
      for (std::size_t k = 0; k < gait.keyframes.size(); k += std::max<std::size_t>(1, gait.keyframes.size() / 4)) {
        poses.push_back(gait.keyframes[k].angles_rad);
        pose_names.push_back(fmt::format("{} phase {:.2f}", gait.name, gait.keyframes[k].phase));
      }
      gait_used = true;
    } catch (const DataError&) {
      for (double a : {30.0, -30.0}) {
        poses.emplace_back(robot.modules.size(), a * M_PI / 180.0);
        pose_names.push_back(fmt::format("all joints {:+.0f} deg", a));
      }
    }

    RobotResults results = open_robot_results(
        cli, true, {{"pose", ""}, {"module", ""}, {"corner", ""}, {"x", "m"}, {"y", "m"}, {"z", "m"}},
        ParameterSet{{"torque_limit_Nm", kTorqueLimit_Nm}, {"pose_count", static_cast<double>(poses.size())},
                     {"gait", gait_used ? o.gait.string() : std::string("none (+/-30 deg poses)")}});

    // Static properties in the zero pose, resting on the floor.
    RobotBenchOptions bench_options;
    bench_options.seed = o.seed;
    ModuleDrivenWorld w = make_module_driven_world(robot, module, bench_options);
    mj_forward(&w.world->model(), &w.world->data());
    {
      std::ofstream xml(results.folder->directory() / "robot.xml");
      xml << w.world->mjcf();
    }
    const double mass = w.world->robot_mass_kg();
    const Eigen::Vector3d com = w.world->centre_of_mass_m();
    std::vector<Eigen::Vector2d> all_xy, floor_xy;
    for (std::size_t i = 0; i < robot.modules.size(); ++i) {
      for (const Eigen::Vector3d& c : module_box_corners_m(*w.world, i)) {
        all_xy.emplace_back(c.x(), c.y());
        if (c.z() < 0.002) floor_xy.emplace_back(c.x(), c.y());
      }
    }
    Eigen::Vector2d lo = all_xy.front(), hi = all_xy.front();
    for (const auto& p : all_xy) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
    const auto support = hull(floor_xy);
    const bool stable = inside(support, com.head<2>());
    std::cout << fmt::format("mass {:.3f} kg, centre of gravity ({:.1f}, {:.1f}, {:.1f}) mm, {} joints\n", mass,
                             com.x() * 1e3, com.y() * 1e3, com.z() * 1e3, w.world->joint_count());
    std::cout << fmt::format("footprint {:.0f} x {:.0f} mm, support polygon {:.0f} cm^2, centre of gravity {} it\n",
                             (hi - lo).x() * 1e3, (hi - lo).y() * 1e3, area(support) * 1e4,
                             stable ? "inside" : "OUTSIDE");

    // Each pose: reach it with the firmware (ramped setpoints), hold, read the shaft torques.
    const double ramp_s = o.quick ? 0.8 : 1.5;
    const double hold_s = o.quick ? 0.4 : 1.0;
    double worst_cantilever = 0.0, worst_floor = 0.0;
    int poses_ok = 0;
    for (std::size_t p = 0; p < poses.size(); ++p) {
      check_interrupt();
      ModuleDrivenWorld pw = make_module_driven_world(robot, module, bench_options);
      for (ModuleJointDrive* m : pw.modules) configure_position_mode(*m);
      const std::vector<double> target = poses[p];
      pw.world->set_tick_callback([&](RobotWorld& world) {
        const double s = std::min(1.0, world.time_s() / ramp_s);
        const double blend = 0.5 - 0.5 * std::cos(M_PI * s);
        for (std::size_t j = 0; j < pw.modules.size(); ++j) set_position_setpoint_rad(*pw.modules[j], blend * target[j]);
      });
      pw.world->step_for(ramp_s);
      std::vector<double> torque_sum(pw.modules.size(), 0.0);
      const auto hold_steps = static_cast<long>(std::lround(hold_s / pw.world->timestep_s()));
      for (long s = 0; s < hold_steps; ++s) {
        pw.world->step();
        for (std::size_t j = 0; j < pw.modules.size(); ++j) torque_sum[j] += pw.modules[j]->shaft_torque_Nm();
      }
      std::vector<double> cantilever, on_floor;
      for (std::size_t j = 0; j < pw.modules.size(); ++j) {
        const double distal = hold_torque(*pw.world, j, true);
        const double proximal = hold_torque(*pw.world, j, false);
        cantilever.push_back(std::abs(distal) < std::abs(proximal) ? distal : proximal);
        on_floor.push_back(torque_sum[j] / static_cast<double>(hold_steps));
      }
      double pc = 0.0, pf = 0.0;
      for (double t : cantilever) pc = std::max(pc, std::abs(t));
      for (double t : on_floor) pf = std::max(pf, std::abs(t));
      worst_cantilever = std::max(worst_cantilever, pc);
      worst_floor = std::max(worst_floor, pf);
      if (pc <= kTorqueLimit_Nm) ++poses_ok;
      std::cout << fmt::format("pose {} ({}): cantilever torque max {:.3f} N m, on the floor max {:.3f} N m -> {}\n", p,
                               pose_names[p], pc, pf, pc <= kTorqueLimit_Nm ? "within 1 N m" : "EXCEEDS 1 N m");
      results->set_result(fmt::format("pose{}_cantilever_torque", p), cantilever, "Nm");
      results->set_result(fmt::format("pose{}_floor_torque", p), on_floor, "Nm");
      for (std::size_t i = 0; i < robot.modules.size(); ++i) {
        const auto corners = module_box_corners_m(*pw.world, i);
        for (std::size_t c = 0; c < 8; ++c) {
          results->append({static_cast<double>(p), static_cast<double>(i), static_cast<double>(c), corners[c].x(),
                           corners[c].y(), corners[c].z()});
        }
      }
    }
    results->set_result("mass", mass, "kg");
    results->set_result("centre_of_gravity", {com.x(), com.y(), com.z()}, "m");
    results->set_result("joint_count", static_cast<double>(w.world->joint_count()), "");
    results->set_result("footprint_length", (hi - lo).x(), "m");
    results->set_result("footprint_width", (hi - lo).y(), "m");
    results->set_result("support_area", area(support), "m2");
    results->set_result("cog_inside_support", stable ? 1.0 : 0.0, "");
    results->set_result("max_cantilever_torque", worst_cantilever, "Nm");
    results->set_result("max_floor_torque", worst_floor, "Nm");
    results->set_result("poses_within_limit", static_cast<double>(poses_ok), "");
    results->finish(RunStatus::complete);
  });
}

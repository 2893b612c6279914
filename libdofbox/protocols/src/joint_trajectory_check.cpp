#include "dofbox/protocols/joint_trajectory_check.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/base/interrupt.hpp"
#include "dofbox/bus/module_commands.hpp"
#include "dofbox/module/torque_rating.hpp"
#include "dofbox/sim_robot/film_strip.hpp"
#include "dofbox/sim_robot/gait_playback.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/sim_robot/robot_dynamics.hpp"
#include "dofbox/sim_robot/robot_geometry.hpp"

namespace dofbox {
namespace {

const char* direction_name(int direction) { return direction == 0 ? "forwards" : "backwards"; }

std::string describe(const TorquePeak& p) {
  return fmt::format("{:+.3f} N m at {} ({}, t = {:.3f} s)", p.torque_Nm, p.joint_name, direction_name(p.direction),
                     p.time_s);
}

// Planned angles, speeds and accelerations at gait time t: central differences of the
// spline (a cubic: exact within a segment, C2 across keyframes).
struct PlannedState {
  std::vector<double> q, qd, qdd;
};
PlannedState planned_state(const Gait& gait, double t, GaitDirection direction) {
  constexpr double d = 1e-3;
  const auto a0 = gait.angles_rad(t - d, direction);
  const auto a1 = gait.angles_rad(t, direction);
  const auto a2 = gait.angles_rad(t + d, direction);
  PlannedState s{a1, a1, a1};
  for (std::size_t j = 0; j < a1.size(); ++j) {
    s.qd[j] = (a2[j] - a0[j]) / (2 * d);
    s.qdd[j] = (a2[j] - 2 * a1[j] + a0[j]) / (d * d);
  }
  return s;
}

// Tracks the largest |torque| and the intervals beyond the rating, per joint.
class TorqueWatch {
 public:
  TorqueWatch(const RobotDescription& robot, double rating_Nm) : robot_(robot), rating_(rating_Nm) {
    open_.assign(robot.modules.size(), -1);
  }
  void sample(int direction, double time_s, std::span<const double> torques, TorquePeak& peak,
              std::vector<TorqueExceedance>* exceedances) {
    for (std::size_t j = 0; j < torques.size(); ++j) {
      const double t = torques[j];
      ++samples_;
      if (std::abs(t) > std::abs(peak.torque_Nm)) {
        peak = {t, j, robot_.modules[j].name, direction, time_s};
      }
      if (exceedances == nullptr) continue;
      if (std::abs(t) > rating_) {
        ++over_;
        if (open_[j] < 0) {
          open_[j] = static_cast<long>(exceedances->size());
          exceedances->push_back({robot_.modules[j].name, direction, time_s, time_s, t});
        }
        TorqueExceedance& e = (*exceedances)[static_cast<std::size_t>(open_[j])];
        e.end_s = time_s;
        if (std::abs(t) > std::abs(e.peak_Nm)) e.peak_Nm = t;
      } else {
        open_[j] = -1;
      }
    }
  }
  void close_all() { std::fill(open_.begin(), open_.end(), -1); }
  double over_fraction() const { return samples_ > 0 ? static_cast<double>(over_) / static_cast<double>(samples_) : 0.0; }

 private:
  const RobotDescription& robot_;
  double rating_;
  std::vector<long> open_;
  long samples_{};
  long over_{};
};

constexpr int kFilmStripStills = 8;  // t = 0, T/8, ..., T: nine pictures

// figures/film_strip_<direction>.png: the movement sequence rendered (film_strip.hpp).
void write_film_strip(Exercise& ex, const RobotWorld& world, const std::vector<FilmStripFrame>& strip,
                      const char* direction) {
  const std::filesystem::path path = ex.folder().figures_directory() / fmt::format("film_strip_{}.png", direction);
  try {
    std::filesystem::create_directories(path.parent_path());
    write_png(path, film_strip(world, strip));
    fmt::print(ex.out(), "film strip: {} ({} pictures, t = 0 ... T)\n", path.string(), strip.size());
  } catch (const RenderUnavailable& e) {
    fmt::print(ex.out(), "film strip: skipped, no picture can be rendered here ({})\n", e.what());
  }
}

}  // namespace

PlannedTrajectoryLimits planned_trajectory_limits(const Gait& gait) {
  PlannedTrajectoryLimits out;
  for (double t = 0.0; t < gait.period_s; t += 1e-3) {
    const auto a0 = gait.angles_rad(t);
    const auto a1 = gait.angles_rad(t + 1e-3);
    for (std::size_t j = 0; j < a0.size(); ++j) {
      out.max_angle_rad = std::max(out.max_angle_rad, std::abs(a0[j]));
      out.max_speed_rad_per_s = std::max(out.max_speed_rad_per_s, std::abs(a1[j] - a0[j]) / 1e-3);
    }
  }
  return out;
}

void check_joint_trajectory(JointTrajectoryCheck& c, Plausibility& p) {
  c.angles_ok = p.within("max_angle", c.planned.max_angle_rad * 180 / M_PI, 0.0, c.range_rad * 180 / M_PI, "deg",
                         "largest planned joint angle (module range, handout 3.2.1)");
  c.speeds_ok = p.within("max_command_speed", c.planned.max_speed_rad_per_s, 0.0, c.speed_limit_rad_per_s, "rad/s",
                         "largest planned joint speed (no-load output speed U / (k_M r))");
  const double limit = c.torque_limit_Nm();
  const bool shaft_ok = std::isfinite(c.max_shaft.torque_Nm) && std::abs(c.max_shaft.torque_Nm) <= limit;
  p.check("max_shaft_torque", shaft_ok,
          fmt::format("measured shaft torque peaks at {}; limit {:.2f} N m = rating {:.2f} N m (handout 3.2.1) less "
                      "the {:.0f} % margin (data/module.toml); {} interval(s) beyond the rating, {:.2f} % of samples",
                      describe(c.max_shaft), limit, c.torque_rating_Nm, 100 * c.required_torque_margin,
                      c.exceedances.size(), 100 * c.over_rating_fraction));
  const bool planned_ok = std::isfinite(c.max_planned.torque_Nm) && std::abs(c.max_planned.torque_Nm) <= limit;
  p.check("max_planned_torque", planned_ok,
          fmt::format("the planned trajectory needs (inverse dynamics) up to {}; limit {:.2f} N m (rating {:.2f} N m "
                      "less the {:.0f} % margin)",
                      describe(c.max_planned), limit, c.torque_rating_Nm, 100 * c.required_torque_margin));
  c.torques_ok = shaft_ok && planned_ok;
  const double relative = c.rms_shaft_torque_Nm > 0 ? c.rms_torque_difference_Nm / c.rms_shaft_torque_Nm : INFINITY;
  c.torques_agree = std::isfinite(c.torque_correlation) && c.torque_correlation >= kMinTorqueCorrelation &&
                    relative <= kMaxRelativeRmsTorqueDifference;
  p.check("planned_vs_measured_torque", c.torques_agree,
          fmt::format("planned (inverse dynamics) vs measured shaft torque: correlation {:.3f} (at least {:.2f}), "
                      "rms difference {:.3f} N m = {:.2f} x the measured rms {:.3f} N m (at most {:.2f} x)",
                      c.torque_correlation, kMinTorqueCorrelation, c.rms_torque_difference_Nm, relative,
                      c.rms_shaft_torque_Nm, kMaxRelativeRmsTorqueDifference));
}

JointTrajectoryCheck run_joint_trajectory_check(Exercise& ex) {
  std::ostream& out = ex.out();
  const ModuleParameters module = nominal_module_parameters();
  const RobotDescription& robot = ex.robot();
  const Gait& gait = ex.gait();
  const std::size_t n = robot.modules.size();
  JointTrajectoryCheck check;
  check.range_rad = module.mechanics.range_rad;
  check.speed_limit_rad_per_s =
      module.bridge.supply_voltage_V / module.motor.torque_constant_Nm_per_A / module.reducer.ratio;
  check.torque_rating_Nm = module.mechanics.max_torque_Nm;
  check.required_torque_margin = module.mechanics.torque_margin;
  check.pwm_limit = kFullPwmLimit;  // as the robot programs run (GaitStreamingOptions)
  const double periods = ex.quick() ? 1.0 : 3.0;
  const double blend_s = gait.period_s;

  std::vector<CsvColumn> columns{{"direction", ""}, {"time", "s"}, {"phase", ""}};
  for (std::size_t j = 0; j < n; ++j) {
    const std::string& m = robot.modules[j].name;
    columns.push_back({m + "_cmd", "rad"});
    columns.push_back({m + "_cmd_speed", "rad_per_s"});
    columns.push_back({m + "_angle", "rad"});
    columns.push_back({m + "_torque_plan", "Nm"});
    columns.push_back({m + "_torque_shaft", "Nm"});
  }
  for (std::size_t j = 0; j < n; ++j) {
    const std::string& m = robot.modules[j].name;
    for (const char* e : {"a", "b"})
      for (const char* c : {"x", "z"}) columns.push_back({fmt::format("{}_{}{}", m, c, e), "m"});
  }
  ResultWriter& results = ex.open_results(
      columns, ParameterSet{{"gait", gait.name}, {"period_s", gait.period_s}, {"range_rad", check.range_rad},
                            {"max_speed_rad_per_s", check.speed_limit_rad_per_s},
                            {"torque_rating_Nm", check.torque_rating_Nm},
                            {"required_torque_margin", check.required_torque_margin},
                            {"pwm_limit", static_cast<double>(check.pwm_limit)},
                            {"interpolation",
                             std::string(gait.interpolation == GaitInterpolation::cubic ? "cubic" : "linear")}});

  check.planned = planned_trajectory_limits(gait);
  fmt::print(out, "planned: max |angle| {:.1f} deg (limit {:.0f}), max |speed| {:.2f} rad/s (limit {:.2f})\n",
             check.planned.max_angle_rad * 180 / M_PI, check.range_rad * 180 / M_PI, check.planned.max_speed_rad_per_s,
             check.speed_limit_rad_per_s);
  fmt::print(out,
             "joints run with pwm_limit {} as the robot programs do: a stalled joint holds up to {:.2f} N m against "
             "the {:.2f} N m rating (pwm_limit {} would bound it, torque_rating.hpp)\n",
             check.pwm_limit, held_output_torque_Nm(module, 127, module.reducer.mesh_efficiency),
             check.torque_rating_Nm, pwm_limit_for_output_torque(module, check.torque_rating_Nm));

  TorqueWatch shaft_watch(robot, check.torque_rating_Nm);
  TorqueWatch planned_watch(robot, check.torque_rating_Nm);
  double sum_shaft2 = 0, sum_plan2 = 0, sum_diff2 = 0, sum_shaft = 0, sum_plan = 0, sum_cross = 0;
  long pairs = 0;
  std::vector<double> shaft(n);
  for (int dir = 0; dir < 2; ++dir) {
    const GaitDirection direction = dir == 0 ? GaitDirection::forwards : GaitDirection::backwards;
    RobotBenchOptions options;
    options.seed = ex.options().seed;
    ModuleDrivenWorld w = make_module_driven_world(robot, module, options);
    auto playback = play_gait_with_modules(w, gait, direction, kRobotJointGains, check.pwm_limit, blend_s);
    RobotWorld& world = *w.world;
    ex.film(world); ex.annotate(dir == 0 ? "forwards" : "backwards");  // video.mp4 (issue 11)
    PlannedInverseDynamics inverse(world);
    const double h = module.tick_period_s();
    world.step_for(blend_s);
    shaft_watch.close_all();
    const double x0 = world.centre_of_mass_m().x();
    const auto ticks = static_cast<long>(std::lround(periods * gait.period_s / h));
    // The film strip's instants: t = i T / 8 of the first period (figures only).
    std::vector<FilmStripFrame> strip;
    int next_still = 0;
    for (long k = 0; k <= ticks; ++k) {
      if (k % 64 == 0) check_interrupt();
      if (next_still <= kFilmStripStills && k == std::lround(next_still * gait.period_s / kFilmStripStills / h)) {
        strip.push_back(film_strip_frame(world, fmt::format("{}/{} T = {:.2f} s", next_still, kFilmStripStills,
                                                            next_still * gait.period_s / kFilmStripStills)));
        ++next_still;
      }
      const double gait_t = playback->gait_time_s - h;  // setpoint written at this tick
      const double time_s = world.time_s() - blend_s;
      const PlannedState plan = planned_state(gait, gait_t, direction);
      const std::vector<double> tau_plan = inverse.torques_Nm(world, plan.q, plan.qd, plan.qdd);
      planned_watch.sample(dir, time_s, tau_plan, check.max_planned, nullptr);
      std::vector<double> row{static_cast<double>(dir), time_s, std::fmod(gait_t / gait.period_s, 1.0)};
      for (std::size_t j = 0; j < n; ++j) {
        const double s = w.modules[j]->shaft_torque_Nm();
        row.insert(row.end(), {plan.q[j], plan.qd[j], world.joint_angle_rad(j), tau_plan[j], s});
        sum_shaft2 += s * s;
        sum_plan2 += tau_plan[j] * tau_plan[j];
        sum_diff2 += (tau_plan[j] - s) * (tau_plan[j] - s);
        sum_shaft += s;
        sum_plan += tau_plan[j];
        sum_cross += s * tau_plan[j];
        ++pairs;
        check.max_tracking_error_rad =
            std::max(check.max_tracking_error_rad, std::abs(plan.q[j] - world.joint_angle_rad(j)));
      }
      for (std::size_t j = 0; j < n; ++j) {
        const auto c = module_box_corners_m(world, j);
        // Box corners 0..3 are at -z of the box frame, 4..7 at +z: the module's two ends.
        const Eigen::Vector3d a = 0.25 * (c[0] + c[1] + c[2] + c[3]);
        const Eigen::Vector3d b = 0.25 * (c[4] + c[5] + c[6] + c[7]);
        row.insert(row.end(), {a.x(), a.z(), b.x(), b.z()});
      }
      results.append(row);
      // The measured torque at every physics step of the tick: no peak between samples.
      for (int s = 0; s < world.steps_per_tick(); ++s) {
        world.step();
        for (std::size_t j = 0; j < n; ++j) shaft[j] = w.modules[j]->shaft_torque_Nm();
        shaft_watch.sample(dir, world.time_s() - blend_s, shaft, check.max_shaft, &check.exceedances);
      }
    }
    (dir == 0 ? check.displacement_forwards_m : check.displacement_backwards_m) = world.centre_of_mass_m().x() - x0;
    write_film_strip(ex, world, strip, direction_name(dir));
  }
  check.over_rating_fraction = shaft_watch.over_fraction();
  if (pairs > 0) {
    const double np = static_cast<double>(pairs);
    check.rms_shaft_torque_Nm = std::sqrt(sum_shaft2 / np);
    check.rms_torque_difference_Nm = std::sqrt(sum_diff2 / np);
    const double cov = sum_cross / np - (sum_shaft / np) * (sum_plan / np);
    const double var_s = sum_shaft2 / np - (sum_shaft / np) * (sum_shaft / np);
    const double var_p = sum_plan2 / np - (sum_plan / np) * (sum_plan / np);
    check.torque_correlation = var_s > 0 && var_p > 0 ? cov / std::sqrt(var_s * var_p) : NAN;
  }
  check_joint_trajectory(check, results.plausibility());

  fmt::print(out, "measured shaft torque: peak {} (rating {:.2f} N m, margin {:+.0f} %, required {:.0f} %: limit {:.2f} N m)\n",
             describe(check.max_shaft), check.torque_rating_Nm,
             100 * (1 - std::abs(check.max_shaft.torque_Nm) / check.torque_rating_Nm), 100 * check.required_torque_margin,
             check.torque_limit_Nm());
  fmt::print(out, "planned torque (inverse dynamics of the plan): peak {} (margin {:+.0f} %)\n",
             describe(check.max_planned),
             100 * (1 - std::abs(check.max_planned.torque_Nm) / check.torque_rating_Nm));
  if (check.exceedances.empty()) {
    fmt::print(out, "no measured torque beyond the rating\n");
  } else {
    fmt::print(out, "{} interval(s) with a measured torque beyond the rating ({:.2f} % of samples):\n",
               check.exceedances.size(), 100 * check.over_rating_fraction);
    for (const TorqueExceedance& e : check.exceedances) {
      fmt::print(out, "  {} {}: t = {:.4f} .. {:.4f} s, peak {:+.3f} N m\n", e.joint_name, direction_name(e.direction),
                 e.start_s, e.end_s, e.peak_Nm);
    }
  }
  fmt::print(out, "planned vs measured torque: correlation {:.3f}, rms difference {:.3f} N m (measured rms {:.3f})\n",
             check.torque_correlation, check.rms_torque_difference_Nm, check.rms_shaft_torque_Nm);
  fmt::print(out, "tracking: max |command - angle| {:.1f} deg\n", check.max_tracking_error_rad * 180 / M_PI);
  fmt::print(out, "moved {:+.1f} mm forwards, {:+.1f} mm backwards over {:.0f} period(s)\n",
             check.displacement_forwards_m * 1e3, check.displacement_backwards_m * 1e3, periods);
  fmt::print(out, "within limits: angles {}, speeds {}, torques {}; torques agree {}\n", check.angles_ok ? "yes" : "NO",
             check.speeds_ok ? "yes" : "NO", check.torques_ok ? "yes" : "NO", check.torques_agree ? "yes" : "NO");
  results.set_result("max_angle", check.planned.max_angle_rad, "rad");
  results.set_result("max_command_speed", check.planned.max_speed_rad_per_s, "rad_per_s");
  results.set_result("torque_rating", check.torque_rating_Nm, "Nm");
  results.set_result("max_shaft_torque", std::abs(check.max_shaft.torque_Nm), "Nm");
  results.set_result("max_shaft_torque_joint", static_cast<double>(check.max_shaft.joint + 1), "");
  results.set_result("max_shaft_torque_direction", static_cast<double>(check.max_shaft.direction), "");
  results.set_result("max_shaft_torque_time", check.max_shaft.time_s, "s");
  results.set_result("max_planned_torque", std::abs(check.max_planned.torque_Nm), "Nm");
  results.set_result("max_planned_torque_joint", static_cast<double>(check.max_planned.joint + 1), "");
  results.set_result("max_planned_torque_direction", static_cast<double>(check.max_planned.direction), "");
  results.set_result("max_planned_torque_time", check.max_planned.time_s, "s");
  results.set_result("torque_margin", 1 - std::abs(check.max_shaft.torque_Nm) / check.torque_rating_Nm, "");
  results.set_result("required_torque_margin", check.required_torque_margin, "");
  results.set_result("torque_limit", check.torque_limit_Nm(), "Nm");
  results.set_result("torque_exceedances", static_cast<double>(check.exceedances.size()), "");
  results.set_result("over_rating_fraction", check.over_rating_fraction, "");
  results.set_result("torque_correlation", check.torque_correlation, "");
  results.set_result("rms_torque_difference", check.rms_torque_difference_Nm, "Nm");
  results.set_result("rms_shaft_torque", check.rms_shaft_torque_Nm, "Nm");
  results.set_result("max_tracking_error", check.max_tracking_error_rad, "rad");
  results.set_result("displacement_forwards", check.displacement_forwards_m, "m");
  results.set_result("displacement_backwards", check.displacement_backwards_m, "m");
  results.set_result("within_limits", (check.angles_ok && check.speeds_ok && check.torques_ok) ? 1.0 : 0.0, "");
  results.finish(RunStatus::complete);
  return check;
}

}  // namespace dofbox

#include "dofbox/protocols/max_mass_sweep.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/lab/gait_streaming.hpp"
#include "dofbox/module/module_load.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/sim_robot/robot_geometry.hpp"

namespace dofbox {

MaxMassProtocol MaxMassProtocol::handout(bool quick, double period_s) {
  if (!(std::isfinite(period_s) && period_s > 0.0)) {
    throw RangeError(fmt::format("MaxMassProtocol::handout: gait period {} s must be > 0", period_s));
  }
  MaxMassProtocol p;
  // Whole periods covering at least 10 s of pushing (quick: 6 s), whatever the gait's
  // period: 5 / 3 periods of a 2 s gait, 3 / 2 of the 4.31 s inchworm wave.
  const double measured_s = quick ? 6.0 : 10.0;
  p.periods = std::max(1, static_cast<int>(std::ceil(measured_s / period_s - 1e-9)));
  p.sweep_kg = quick ? std::vector<double>{0.2, 0.5, 1.0, 2.0, 3.0}
                     : std::vector<double>{0.2, 0.4, 0.6, 0.8, 1.0, 1.3, 1.6, 2.0, 2.5, 3.0};
  p.bisections = quick ? 3 : 5;
  return p;
}

std::vector<MassTrial> sweep_masses(const std::vector<double>& sweep, int bisections,
                                    const std::function<MassTrial(double)>& trial) {
  std::vector<MassTrial> trials;
  double lo = NAN, hi = NAN;
  for (double m : sweep) {
    trials.push_back(trial(m));
    if (trials.back().moved) {
      lo = m;
    } else {
      hi = m;
      break;
    }
  }
  if (!std::isnan(lo) && !std::isnan(hi)) {
    for (int i = 0; i < bisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      trials.push_back(trial(mid));
      (trials.back().moved ? lo : hi) = mid;
    }
  }
  return trials;
}

double gait_joint_travel_rad(const Gait& gait) {
  constexpr int kSamples = 2000;
  double travel = 0.0;
  std::vector<double> before = gait.angles_rad(0.0);
  for (int k = 1; k <= kSamples; ++k) {
    const std::vector<double> now = gait.angles_rad(gait.period_s * k / kSamples);
    for (std::size_t j = 0; j < now.size(); ++j) travel += std::abs(now[j] - before[j]);
    before = now;
  }
  return travel;
}

MaxMassBounds predict_max_mass_bounds(const MaxMassInputs& in) {
  MaxMassBounds b;
  b.traction_mass_kg = in.robot_mass_kg * in.floor_friction / in.payload_friction;
  b.pushing_lever_m_per_rad = in.min_speed_m_s * in.period_s / in.joint_travel_rad;
  b.torque_mass_kg = in.torque_rating_Nm / b.pushing_lever_m_per_rad / (in.payload_friction * kGravity_m_s2);
  const bool traction = !(b.torque_mass_kg < b.traction_mass_kg);
  b.binding = traction ? "traction" : "torque";
  b.binding_mass_kg = traction ? b.traction_mass_kg : b.torque_mass_kg;
  return b;
}

bool sweep_is_monotone(const std::vector<MassTrial>& trials, double tolerance_m_s) {
  for (const MassTrial& a : trials) {
    for (const MassTrial& b : trials) {
      if (a.mass_kg >= b.mass_kg) continue;  // a lighter than b
      if (b.moved && !a.moved) return false;
      if (b.mean_speed_m_s > a.mean_speed_m_s + tolerance_m_s) return false;
    }
  }
  return true;
}

MaxMassResult evaluate_max_mass(std::vector<MassTrial> trials, const MaxMassInputs& inputs) {
  MaxMassResult r;
  r.trials = std::move(trials);
  r.bounds = predict_max_mass_bounds(inputs);
  r.robot_mass_kg = inputs.robot_mass_kg;
  r.first_unmoved_mass_kg = NAN;
  double lo = NAN;
  const MassTrial* lightest = nullptr;
  for (const MassTrial& t : r.trials) {
    if (t.moved && (std::isnan(lo) || t.mass_kg > lo)) lo = t.mass_kg;
    if (!t.moved && (std::isnan(r.first_unmoved_mass_kg) || t.mass_kg < r.first_unmoved_mass_kg)) {
      r.first_unmoved_mass_kg = t.mass_kg;
    }
    if (!lightest || t.mass_kg < lightest->mass_kg) lightest = &t;
  }
  r.max_mass_kg = std::isnan(lo) ? 0.0 : lo;
  r.resolution_kg = r.first_unmoved_mass_kg - lo;  // NaN when either is missing
  r.monotone = sweep_is_monotone(r.trials, inputs.min_speed_m_s);
  if (lightest) {
    const double needed = inputs.min_speed_m_s * inputs.periods * inputs.period_s;
    // At a bench the robot's own advance is not measured: the light payload moving is the sign.
    r.robot_advanced = std::isnan(lightest->robot_displacement_m) ? lightest->moved
                                                                  : lightest->robot_displacement_m >= needed;
  }
  return r;
}

bool check_max_mass(const MaxMassResult& r, Plausibility& p) {
  const double resolution = std::isnan(r.resolution_kg) ? 0.0 : r.resolution_kg;
  bool ok = p.within("max_mass", r.max_mass_kg, 0.0, r.bounds.binding_mass_kg + resolution, "kg",
                     fmt::format("at most the binding ({}) bound {:.3f} kg plus the sweep's resolution {:.3f} kg",
                                 r.bounds.binding, r.bounds.binding_mass_kg, resolution));
  ok &= p.check("sweep_monotone", r.monotone,
                r.monotone ? "every payload moved is lighter than every one not moved, speeds fall with mass"
                           : "not monotone: a heavier payload moved (or moved faster) where a lighter one did "
                             "not, so the bisection's bracket means nothing");
  ok &= p.check("robot_advanced", r.robot_advanced,
                r.robot_advanced ? "the robot advanced with the lightest payload"
                                 : "the robot did not advance with the lightest payload: no gait, or it slips");
  return ok;
}

namespace {

// The front of the robot in its zero pose: the largest x of any module box corner.
double head_x_m(const RobotDescription& robot, const ModuleParameters& module, const MjcfOptions& mjcf) {
  RobotWorld w(robot, module, mjcf);
  double head_x = -1e9;
  for (std::size_t j = 0; j < w.joint_count(); ++j) {
    for (const auto& c : module_box_corners_m(w, j)) head_x = std::max(head_x, c.x());
  }
  return head_x;
}

}  // namespace

MaxMassResult run_max_mass_sweep(Exercise& ex, const MaxMassProtocol& protocol) {
  std::ostream& out = ex.out();
  const ModuleParameters module = nominal_module_parameters();
  const RobotDescription& robot = ex.robot();
  const Gait& gait = ex.gait();
  const double T = gait.period_s;
  const MjcfOptions base_mjcf;
  MaxMassInputs inputs;
  inputs.robot_mass_kg = robot_mass_kg(robot, module, base_mjcf);
  inputs.floor_friction = base_mjcf.floor_friction;
  inputs.payload_friction = protocol.payload_friction;
  inputs.torque_rating_Nm = module.mechanics.max_torque_Nm;  // data/module.toml, handout 3.2.1
  inputs.joint_travel_rad = gait_joint_travel_rad(gait);
  inputs.period_s = T;
  inputs.min_speed_m_s = protocol.min_speed_m_s;
  inputs.periods = protocol.periods;
  const MaxMassBounds bounds = predict_max_mass_bounds(inputs);
  ResultWriter& results = ex.open_results(
      {{"mass", "kg"}, {"payload_displacement", "m"}, {"payload_mean_speed", "m_per_s"},
       {"payload_slowest_period_speed", "m_per_s"}, {"robot_displacement", "m"}, {"moved", ""},
       {"contact_force_mean", "N"}, {"contact_force_p95", "N"}, {"contact_fraction", ""},
       {"contact_force_z_mean", "N"}},
      ParameterSet{{"gait", gait.name}, {"periods", static_cast<double>(protocol.periods)},
                   {"period_s", T}, {"min_speed_m_s", protocol.min_speed_m_s},
                   {"payload_friction", protocol.payload_friction}, {"robot_mass_kg", inputs.robot_mass_kg},
                   {"robot_friction", inputs.floor_friction}, {"torque_rating_Nm", inputs.torque_rating_Nm},
                   {"joint_travel_rad", inputs.joint_travel_rad}, {"binding_bound", bounds.binding}});
  fmt::print(out, "criterion: moved = mean payload speed over {} whole gait periods >= {:.1f} mm/s\n",
             protocol.periods, protocol.min_speed_m_s * 1e3);
  fmt::print(out, "bound (traction): m <= m_robot mu_floor / mu_payload = {:.3f} kg x {:.2f} / {:.2f} = {:.0f} g\n",
             inputs.robot_mass_kg, inputs.floor_friction, inputs.payload_friction, bounds.traction_mass_kg * 1e3);
  fmt::print(out,
             "bound (torque rating {:.2f} N m at the pushing lever v_min T / joint travel = {:.4f} m / {:.2f} rad = "
             "{:.2f} mm/rad): m <= tau / lever / (mu_payload g) = {:.0f} g\n",
             inputs.torque_rating_Nm, protocol.min_speed_m_s * T, inputs.joint_travel_rad,
             bounds.pushing_lever_m_per_rad * 1e3, bounds.torque_mass_kg * 1e3);
  fmt::print(out, "binding: {} ({:.0f} g)\n", bounds.binding, bounds.binding_mass_kg * 1e3);
  GaitStreamer streamer(ex.bus(), ex.clock(), ex.modules(), gait);
  streamer.set_command_observer(ex.annotator());  // the video overlay (issue 11)
  streamer.set_pose_sink(ex.pose_sink());       // a real bench: the live view and video from encoder readings
  const GaitSegment walk{GaitCommand::forwards, (protocol.periods + 1) * T};
  RobotBench* simulated = ex.simulated_robot();
  const double head_x = simulated ? head_x_m(robot, module, base_mjcf) : NAN;

  auto trial = [&](double mass) {
    MassTrial t;
    t.mass_kg = mass;
    ex.annotate(fmt::format("{:.0f} g", mass * 1e3), "payload");  // the video overlay (issue 11)
    const double measured_s = protocol.periods * T;
    if (simulated) {
      MjcfOptions mjcf = base_mjcf;
      PayloadOptions p;
      p.mass_kg = mass;
      p.size_m = {0.08, 0.15, 0.08};
      p.centre_xy_m = {head_x + 0.5 * p.size_m.x() + 0.003, 0.0225};
      p.friction = protocol.payload_friction;
      mjcf.payload = p;
      simulated->restart(mjcf);
      // Ground truth at every firmware tick (in the bench's lock, as the world steps).
      std::vector<double> fx;
      double fz = 0.0;
      long ticks = 0;
      simulated->with_world([&](RobotWorld& w, std::vector<ModuleJointDrive*>&) {
        w.set_tick_callback([&](RobotWorld& world) {
          ++ticks;
          const Eigen::Vector3d F = world.contact_force_robot_on_payload_N();
          if (F.norm() > 1e-6) {
            fx.push_back(F.x());
            fz += F.z();
          }
        });
      });
      // However the walk ends (Ctrl-C, a bus error), the callback goes with this scope.
      struct Uninstall {
        RobotBench& bench;
        ~Uninstall() {
          try {
            bench.with_world([](RobotWorld& w, std::vector<ModuleJointDrive*>&) { w.set_tick_callback({}); });
          } catch (...) {  // the world failed: nothing left to call the callback
          }
        }
      } uninstall{*simulated};
      // Payload and robot at the gait's period boundaries after the blend-in period.
      std::vector<double> payload_x;
      std::vector<double> robot_x;
      auto mark = [&] {
        simulated->with_world([&](RobotWorld& w, std::vector<ModuleJointDrive*>&) {
          payload_x.push_back(w.payload_position_m().x());
          robot_x.push_back(w.centre_of_mass_m().x());
        });
      };
      streamer.program_joints();
      streamer.run(walk, [&](const GaitCycle& c) {
        if (c.gait_time_s >= T * static_cast<double>(payload_x.size() + 1) &&
            payload_x.size() < static_cast<std::size_t>(protocol.periods) + 1) {
          mark();
        }
        return true;
      });
      if (payload_x.size() < static_cast<std::size_t>(protocol.periods) + 1) mark();  // the walk's end
      simulated->with_world([&](RobotWorld& w, std::vector<ModuleJointDrive*>&) { w.set_tick_callback({}); });
      t.displacement_m = payload_x.back() - payload_x.front();
      t.robot_displacement_m = robot_x.back() - robot_x.front();
      t.slowest_period_speed_m_s = INFINITY;
      for (std::size_t k = 1; k < payload_x.size(); ++k) {
        t.slowest_period_speed_m_s = std::min(t.slowest_period_speed_m_s, (payload_x[k] - payload_x[k - 1]) / T);
      }
      t.contact_fraction = ticks > 0 ? static_cast<double>(fx.size()) / static_cast<double>(ticks) : 0.0;
      t.contact_force_z_mean_N = fx.empty() ? 0.0 : fz / static_cast<double>(fx.size());
      t.contact_force_mean_N = 0.0;
      t.contact_force_p95_N = 0.0;
      if (!fx.empty()) {
        for (double v : fx) t.contact_force_mean_N += v;
        t.contact_force_mean_N /= static_cast<double>(fx.size());
        std::sort(fx.begin(), fx.end());
        t.contact_force_p95_N = fx[fx.size() * 95 / 100];
      }
    } else {
      BenchOperator& op = ex.bench_operator();
      op.instruct(fmt::format("Put a {:.0f} g mass in front of the robot's head, touching it; mark its position.",
                              mass * 1e3));
      op.wait_for_operator("mass placed");
      streamer.program_joints();
      streamer.run(walk);
      // The whole walk, blend-in included: the student measures from the mark.
      t.displacement_m = op.ask_number("distance the mass was pushed [cm]", "cm") * 1e-2;
      t.robot_displacement_m = t.slowest_period_speed_m_s = NAN;
      t.contact_force_mean_N = t.contact_force_p95_N = t.contact_fraction = t.contact_force_z_mean_N = NAN;
    }
    t.mean_speed_m_s = t.displacement_m / measured_s;
    t.moved = t.mean_speed_m_s >= protocol.min_speed_m_s;
    fmt::print(out,
               "payload {:6.0f} g: {:+6.1f} mm in {} periods, mean {:5.1f} mm/s ({}), robot {:+6.1f} mm, contact "
               "force mean {:.2f} N, p95 {:.2f} N, in contact {:.0f} %\n",
               mass * 1e3, t.displacement_m * 1e3, protocol.periods, t.mean_speed_m_s * 1e3,
               t.moved ? "moved" : "NOT moved", t.robot_displacement_m * 1e3, t.contact_force_mean_N,
               t.contact_force_p95_N, t.contact_fraction * 100);
    results.append({t.mass_kg, t.displacement_m, t.mean_speed_m_s, t.slowest_period_speed_m_s,
                    t.robot_displacement_m, t.moved ? 1.0 : 0.0, t.contact_force_mean_N, t.contact_force_p95_N,
                    t.contact_fraction, t.contact_force_z_mean_N});
    return t;
  };
  const MaxMassResult r = evaluate_max_mass(sweep_masses(protocol.sweep_kg, protocol.bisections, trial), inputs);
  fmt::print(out, "maximum mass moved: {:.0f} g (first not moved: {:.0f} g, resolution {:.0f} g)\n",
             r.max_mass_kg * 1e3, r.first_unmoved_mass_kg * 1e3, r.resolution_kg * 1e3);
  fmt::print(out, "measured / binding bound ({}): {:.2f}\n", bounds.binding, r.max_mass_kg / bounds.binding_mass_kg);
  results.set_result("max_mass", r.max_mass_kg, "kg");
  results.set_result("first_unmoved_mass", r.first_unmoved_mass_kg, "kg");
  results.set_result("resolution", r.resolution_kg, "kg");
  results.set_result("traction_bound_mass", bounds.traction_mass_kg, "kg");
  results.set_result("torque_bound_mass", bounds.torque_mass_kg, "kg");
  results.set_result("pushing_lever", bounds.pushing_lever_m_per_rad, "m_per_rad");
  results.set_result("binding_bound_mass", bounds.binding_mass_kg, "kg");
  results.set_result("max_mass_over_binding_bound", r.max_mass_kg / bounds.binding_mass_kg, "");
  results.set_result("monotone", r.monotone ? 1.0 : 0.0, "");
  results.set_result("robot_advanced", r.robot_advanced ? 1.0 : 0.0, "");
  results.set_result("robot_mass", r.robot_mass_kg, "kg");
  check_max_mass(r, results.plausibility());
  results.finish(RunStatus::complete);
  return r;
}

}  // namespace dofbox

#include "dofbox/base/sample_statistics.hpp"
#include "dofbox/protocols/efficiency_exercise.hpp"

#include <cmath>
#include <map>
#include <string_view>
#include <numbers>
#include <ostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/base/linear_fit.hpp"
#include "dofbox/bus/module_commands.hpp"

namespace dofbox {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

EfficiencyProtocol EfficiencyProtocol::handout(bool quick) {
  EfficiencyProtocol p;
  if (quick) {
    p.loads_Nm = {0.0, 0.2, 0.4};
    p.sweep.range_rad = 40.0 * kDeg;
    p.sweep.speed_rad_s = 0.3;
    p.break_away_repetitions = 2;
  }
  return p;
}

std::vector<CsvColumn> efficiency_columns() {
  return {{"load_amplitude", "Nm"}, {"time", "s"},           {"output_angle", "rad"},  {"motor_current", "A"},
          {"direction", ""},        {"output_torque", "Nm"}, {"motor_torque", "Nm"}, {"efficiency", ""}};
}

ParameterSet efficiency_parameters(const EfficiencyProtocol& p, const ModuleParameters& nominal) {
  return ParameterSet{{"reduction_ratio", nominal.reducer.ratio},
                      {"torque_constant_Nm_per_A", nominal.motor.torque_constant_Nm_per_A},
                      {"sweep_speed_rad_s", p.sweep.speed_rad_s},
                      {"sweep_range_rad", p.sweep.range_rad},
                      {"sample_period_s", p.sweep.sample_period_s}};
}

double efficiency_load_sd_Nm(double reading_sd_m) { return BarLoad{}.mass_kg * kGravity_m_s2 * reading_sd_m; }

void check_efficiency_plausibility(Plausibility& p, const EfficiencyExerciseResult& result,
                                   std::span<const EfficiencySample> samples, const ModuleParameters& nominal) {
  const EfficiencyAnalysis& a = result.analysis;
  const double r = nominal.reducer.ratio;
  const double kM = nominal.motor.torque_constant_Nm_per_A;
  constexpr std::string_view kGear = "a gear cannot give out more power than it takes in (handout 5.3.1)";
  p.positive_at_most("mesh efficiency lifting", a.mesh_efficiency_lifting, 1.0, "", kGear);
  p.positive_at_most("mesh efficiency lowering", a.mesh_efficiency_lowering, 1.0, "", kGear);
  auto not_above = [&](const std::string& name, double sd, double value, std::string_view unit) {
    const bool ok = std::isfinite(sd) && std::isfinite(value) && sd <= std::abs(value);
    p.check(name + " uncertainty", ok,
            fmt::format("{} = {:.4g} +/- {:.4g} {}: {}", name, value, sd, unit,
                        ok ? "the uncertainty is not larger than the value"
                           : "the uncertainty is larger than the value: the measurement says nothing"));
  };
  not_above("mesh efficiency lifting", a.mesh_efficiency_lifting_sd, a.mesh_efficiency_lifting, "");
  not_above("mesh efficiency lowering", a.mesh_efficiency_lowering_sd, a.mesh_efficiency_lowering, "");
  // Friction at the motor is positive and below the motor's stall torque at the bridge's
  // supply (handout 3.2.2: k_M U / R = 15 mN m at 9 V): more could never be overcome.
  const double stall_Nm = kM * nominal.bridge.supply_voltage_V / nominal.motor.resistance_ohm;
  constexpr std::string_view kFriction =
      "dry friction at the motor: positive, and below the motor's stall torque k_M U / R (handout 3.2.2)";
  p.positive_at_most("dynamic friction", a.dynamic_friction_Nm, stall_Nm, "Nm", kFriction);
  p.positive_at_most("static friction", result.static_friction_Nm, stall_Nm, "Nm", kFriction);
  not_above("dynamic friction", a.dynamic_friction_sd_Nm, a.dynamic_friction_Nm, "N m");
  not_above("static friction", result.static_friction_sd_Nm, result.static_friction_Nm, "N m");
  // Handout 5.3.1: the static (break-away) friction is higher than the dynamic one;
  // allowed to fall short by twice the combined uncertainty of the two means.
  const std::size_t n_break = result.break_away_Nm.size();
  const double static_mean_sd =
      n_break >= 2 && std::isfinite(result.static_friction_sd_Nm) ? result.static_friction_sd_Nm / std::sqrt(double(n_break)) : 0.0;
  const double margin_Nm = 2.0 * std::hypot(static_mean_sd, a.dynamic_friction_sd_Nm);
  const bool stiction_ok = result.static_friction_Nm >= a.dynamic_friction_Nm - margin_Nm;
  p.check("static above dynamic friction", stiction_ok,
          fmt::format("static {:.3f} mN m {} dynamic {:.3f} mN m - 2 sd ({:.3f} mN m): the break-away friction "
                      "is higher than the sliding one (handout 5.3.1)",
                      1e3 * result.static_friction_Nm, stiction_ok ? ">=" : "<", 1e3 * a.dynamic_friction_Nm,
                      1e3 * margin_Nm));
  // The mass was really moved: lifting, the motor must supply at least M / r more torque
  // for a load M more (efficiency <= 1), so the mean motor torque of the largest load
  // exceeds the smallest's by at least (A_max - A_min) mean(cos theta) / r. Half of that
  // is required (the current is noisy); a mass left in place gives ~0.
  std::map<double, std::pair<double, double>> lift_torque;  // load -> (sum k_M i, sum cos)
  std::map<double, std::size_t> lift_n;
  for (const EfficiencySample& s : samples) {
    if (s.direction <= 0) continue;
    auto& sums = lift_torque[s.load_amplitude_Nm];
    sums.first += kM * s.motor_current_A;
    sums.second += std::cos(s.output_angle_rad);
    ++lift_n[s.load_amplitude_Nm];
  }
  if (lift_torque.size() >= 2) {
    const auto& [lo_load, lo] = *lift_torque.begin();
    const auto& [hi_load, hi] = *lift_torque.rbegin();
    const double n_lo = static_cast<double>(lift_n[lo_load]);
    const double n_hi = static_cast<double>(lift_n[hi_load]);
    const double rise_Nm = hi.first / n_hi - lo.first / n_lo;
    const double cos_mean = 0.5 * (hi.second / n_hi + lo.second / n_lo);
    const double least_Nm = (hi_load - lo_load) * cos_mean / r;
    const bool moved = rise_Nm >= 0.5 * least_Nm;
    p.check("mass moved", moved,
            fmt::format("lifting, the motor torque rose by {:.3f} mN m from the {:.1f} to the {:.1f} N m load; a "
                        "gear (efficiency <= 1) needs at least {:.3f} mN m, half of it is required{}",
                        1e3 * rise_Nm, lo_load, hi_load, 1e3 * least_Nm,
                        moved ? "" : ": was the mass moved to each mark?"));
  }
}

EfficiencyExerciseResult run_efficiency_exercise(const ProtocolContext& context, ResultWriter& out,
                                                 std::uint8_t m, const EfficiencyProtocol& protocol,
                                                 SimulatedBench* simulated) {
  const ModuleParameters nominal = nominal_module_parameters();
  const double r = nominal.reducer.ratio;
  const double kM = nominal.motor.torque_constant_Nm_per_A;
  const SweepOptions& sweep = protocol.sweep;
  BenchOperator& op = context.bench_operator;

  context.step("Place the balanced bar on the module, without the mass, and connect bus and power.");
  op.set_bar_load(m, 0.0);
  configure_tracking_gains(context, m);

  context.step("Static friction: the PWM rises step by step until the motor breaks away (unloaded bar).");
  EfficiencyExerciseResult result;
  for (int k = 0; k < protocol.break_away_repetitions; ++k) {
    for (int direction : {+1, -1}) {
      const BreakAway b = measure_break_away(context, m, direction, kM);
      result.break_away_Nm.push_back(b.torque_Nm);
      result.break_away_direction.push_back(direction);
      fmt::print(context.out, "    break-away {:+d}: PWM {:3d}, {:.1f} mA -> {:.3f} mN m at the motor\n", direction,
                 b.pwm, 1e3 * b.current_A, 1e3 * b.torque_Nm);
    }
  }

  std::vector<EfficiencySample> samples;
  std::vector<double> placed_loads_Nm;  // simulated bench: where the operator really put the mass
  std::size_t done = 0;
  for (double load : protocol.loads_Nm) {
    context.step(fmt::format("Load {:.1f} N m: the bar is moved slowly from {:.0f} deg up to {:+.0f} deg and back.",
                             load, -sweep.range_rad / kDeg, sweep.range_rad / kDeg));
    op.set_bar_load(m, load);
    if (simulated != nullptr) {
      simulated->with_module(m, [&](SimulatedModule& module) {
        const auto& bar = module.plant().load().bar_load();
        placed_loads_Nm.push_back(bar ? bar->gravity_torque_amplitude_Nm : 0.0);
      });
    }
    sweep_load(context, m, load, sweep, [&](double t, const EfficiencySample& s) {
      samples.push_back(s);
      const double output_Nm = load * std::cos(s.output_angle_rad);
      const double eta = apparent_efficiency(s, r, kM, 0.05);
      out.append({load, t, s.output_angle_rad, s.motor_current_A, static_cast<double>(s.direction), output_Nm,
                  kM * s.motor_current_A, eta});
    });
    context.report_progress(++done, protocol.loads_Nm.size(), "loads");
  }
  set_mode(context.bus, m, ControlMode::off);

  // Each mass is placed on its mark as well as a ruler is read (bench_operator.hpp):
  // sd m g u in the load amplitude, u the reading sd, m the bar's mass (module_load.hpp).
  const double load_sd_Nm = efficiency_load_sd_Nm(op.ruler_reading_sd_m());
  const EfficiencyAnalysis a = analyse_efficiency(samples, r, kM, 0.05, 0.1745, load_sd_Nm);
  result.analysis = a;
  result.static_friction_Nm = sample_mean(result.break_away_Nm);
  result.static_friction_sd_Nm = sample_standard_deviation(result.break_away_Nm);

  std::ostream& o = context.out;
  o << "\nResults (motor-shaft torques)\n";
  o << fmt::format("  mesh efficiency, lifting : {:.3f} +/- {:.3f}\n", a.mesh_efficiency_lifting, a.mesh_efficiency_lifting_sd);
  o << fmt::format("  mesh efficiency, lowering: {:.3f} +/- {:.3f}\n", a.mesh_efficiency_lowering, a.mesh_efficiency_lowering_sd);
  o << fmt::format("  dynamic friction         : {:.3f} +/- {:.3f} mN m\n", 1e3 * a.dynamic_friction_Nm, 1e3 * a.dynamic_friction_sd_Nm);
  o << fmt::format("  static friction          : {:.3f} +/- {:.3f} mN m ({} break-aways)\n", 1e3 * result.static_friction_Nm,
                   1e3 * result.static_friction_sd_Nm, result.break_away_Nm.size());
  o << fmt::format("  (the +/- include the loads' placement, sd {:.2f} mN m each: efficiency {:.4f} | {:.4f}, friction "
                   "{:.4f} mN m)\n",
                   1e3 * load_sd_Nm, a.mesh_efficiency_lifting_sd_from_loads, a.mesh_efficiency_lowering_sd_from_loads,
                   1e3 * a.dynamic_friction_sd_from_loads_Nm);
  o << "  handout efficiency M_out/(r M_in) per load (lifting | lowering):\n";
  std::vector<double> per_load, lift, lift_sd, lower, lower_sd, model;
  for (const LoadEfficiency& e : a.per_load) {
    const double modelled = dry_friction_efficiency(e.load_amplitude_Nm, a.mesh_efficiency_lifting, a.dynamic_friction_Nm, r);
    // A row is printed only where it has a value: with no load (or too few samples in a
    // direction) the efficiency is a ratio without a defined value, and says so.
    const auto cell = [](double mean, double sd, std::size_t n) {
      if (n == 0 || !std::isfinite(mean)) return std::string("  -  ");
      return std::isfinite(sd) ? fmt::format("{:.3f} +/- {:.3f}", mean, sd) : fmt::format("{:.3f} (one sample)", mean);
    };
    const bool lifting_ok = e.lifting_n > 0 && std::isfinite(e.lifting_mean);
    const bool lowering_ok = e.lowering_n > 0 && std::isfinite(e.lowering_mean);
    if (!lifting_ok && !lowering_ok) {
      o << fmt::format("    {:.1f} N m: no value: {}\n", e.load_amplitude_Nm,
                       e.load_amplitude_Nm < 0.05 ? "no load, so no output torque M_out: M_out/(r M_in) is undefined"
                                                  : "no sample with an output torque above 0.05 N m");
    } else {
      o << fmt::format("    {:.1f} N m: {} | {}   model {}\n", e.load_amplitude_Nm, cell(e.lifting_mean, e.lifting_sd, e.lifting_n),
                       cell(e.lowering_mean, e.lowering_sd, e.lowering_n),
                       std::isfinite(modelled) ? fmt::format("{:.3f}", modelled) : std::string("-"));
    }
    per_load.push_back(e.load_amplitude_Nm);
    lift.push_back(e.lifting_mean);
    lift_sd.push_back(e.lifting_sd);
    lower.push_back(e.lowering_mean);
    lower_sd.push_back(e.lowering_sd);
    model.push_back(modelled);
  }

  out.set_result("mesh_efficiency_lifting", a.mesh_efficiency_lifting, "");
  out.set_result("mesh_efficiency_lifting_sd", a.mesh_efficiency_lifting_sd, "");
  out.set_result("mesh_efficiency_lowering", a.mesh_efficiency_lowering, "");
  out.set_result("mesh_efficiency_lowering_sd", a.mesh_efficiency_lowering_sd, "");
  out.set_result("efficiency", 0.5 * (a.mesh_efficiency_lifting + a.mesh_efficiency_lowering), "");
  out.set_result("dynamic_friction_Nm", a.dynamic_friction_Nm, "Nm");
  out.set_result("dynamic_friction_sd_Nm", a.dynamic_friction_sd_Nm, "Nm");
  out.set_result("static_friction_Nm", result.static_friction_Nm, "Nm");
  out.set_result("static_friction_sd_Nm", result.static_friction_sd_Nm, "Nm");
  out.set_result("load_amplitude_Nm", per_load, "Nm");
  out.set_result("efficiency_lifting_per_load", lift, "");
  out.set_result("efficiency_lifting_per_load_sd", lift_sd, "");
  out.set_result("efficiency_lowering_per_load", lower, "");
  out.set_result("efficiency_lowering_per_load_sd", lower_sd, "");
  out.set_result("efficiency_model_per_load", model, "");
  std::vector<double> bins, bin_mean, bin_sd;
  for (const PositionEfficiency& p : a.per_position) {
    bins.push_back(p.angle_rad);
    bin_mean.push_back(p.lifting_mean);
    bin_sd.push_back(p.lifting_sd);
  }
  out.set_result("position_bin_rad", bins, "rad");
  out.set_result("efficiency_lifting_per_position", bin_mean, "");
  out.set_result("efficiency_lifting_per_position_sd", bin_sd, "");
  out.set_result("load_amplitude_sd_Nm", load_sd_Nm, "Nm");
  out.set_result("mesh_efficiency_lifting_sd_from_loads", a.mesh_efficiency_lifting_sd_from_loads, "");
  out.set_result("mesh_efficiency_lowering_sd_from_loads", a.mesh_efficiency_lowering_sd_from_loads, "");
  out.set_result("dynamic_friction_sd_from_loads_Nm", a.dynamic_friction_sd_from_loads_Nm, "Nm");
  out.mat().add_column("break_away_torque_Nm", result.break_away_Nm);
  out.mat().add_column("break_away_direction", result.break_away_direction);

  if (simulated != nullptr) {
    // Ground truth of the simulated module, for checking the method (never shown at a bench).
    simulated->with_module(m, [&](SimulatedModule& module) {
      const ReducerParameters& truth = module.parameters().reducer;
      out.set_result("truth_mesh_efficiency", truth.mesh_efficiency, "");
      out.set_result("truth_dynamic_friction_Nm", truth.coulomb_friction_Nm, "Nm");
      out.set_result("truth_static_friction_Nm", truth.static_friction_Nm, "Nm");
    });
    out.set_result("truth_load_amplitude_Nm", placed_loads_Nm, "Nm");
  }
  check_efficiency_plausibility(out.plausibility(), result, samples, nominal);
  out.finish(RunStatus::complete);
  return result;
}

}  // namespace dofbox

// Exercise 1 (handout 5.3.1): the reducer's efficiency against load and position,
// lifting and lowering, at a near-motionless speed; static and dynamic friction.
//
//   build/bin/ex01_reducer_efficiency                 # simulated bench
//   build/bin/ex01_reducer_efficiency --port /dev/ttyUSB0
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "dofbox/efficiency_experiment.hpp"
#include "dofbox/exercise.hpp"
#include "dofbox/module_parameters.hpp"

using namespace dofbox;

int main(int argc, char** argv) {
  ExerciseCli cli("ex01_reducer_efficiency", "Exercise 1: measurement of the reducer's efficiency (handout 5.3.1)");
  SweepOptions sweep;
  std::vector<double> loads_Nm = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};  // handout 5.3.1.1.1
  int break_away_repetitions = 5;
  cli.app().add_option("--loads", loads_Nm, "bar loads [N m] (handout: 0.0 ... 0.5)")->check(CLI::Range(0.0, 1.0));
  cli.app().add_option("--speed", sweep.speed_rad_s, "sweep speed at the output [rad/s]")->check(CLI::Range(0.01, 1.0));
  cli.app().add_option("--range-deg", sweep.range_rad, "sweep from -range to +range [deg]")
      ->check(CLI::Range(10.0, 85.0))
      ->transform([](std::string v) { return std::to_string(std::stod(v) * std::numbers::pi / 180.0); });

  return run_exercise(cli, argc, argv, [&](Exercise& ex) {
    if (ex.quick()) {
      loads_Nm = {0.0, 0.2, 0.4};
      sweep.range_rad = 40.0 * std::numbers::pi / 180.0;
      sweep.speed_rad_s = 0.3;
      break_away_repetitions = 2;
    }
    const ModuleParameters nominal = nominal_module_parameters();
    const double r = nominal.reducer.ratio;
    const double kM = nominal.motor.torque_constant_Nm_per_A;
    BenchOperator& op = ex.bench_operator();
    const std::uint8_t m = ex.module();

    ResultWriter& out = ex.open_results(
        {{"load_amplitude", "Nm"}, {"time", "s"}, {"output_angle", "rad"}, {"motor_current", "A"},
         {"direction", ""}, {"output_torque", "Nm"}, {"motor_torque", "Nm"}, {"efficiency", ""}},
        {{"reduction_ratio", r}, {"torque_constant_Nm_per_A", kM}, {"sweep_speed_rad_s", sweep.speed_rad_s},
         {"sweep_range_rad", sweep.range_rad}, {"sample_period_s", sweep.sample_period_s}});

    ex.step("Place the balanced bar on the module, without the mass, and connect bus and power.");
    op.set_bar_load(m, 0.0);
    configure_tracking_gains(ex);

    ex.step("Static friction: the PWM rises step by step until the motor breaks away (unloaded bar).");
    std::vector<double> break_away_Nm;
    std::vector<double> break_away_direction;
    for (int k = 0; k < break_away_repetitions; ++k) {
      for (int direction : {+1, -1}) {
        const BreakAway b = measure_break_away(ex, direction, kM);
        break_away_Nm.push_back(b.torque_Nm);
        break_away_direction.push_back(direction);
        ex.out() << fmt::format("    break-away {:+d}: PWM {:3d}, {:.1f} mA -> {:.3f} mN m at the motor\n",
                                direction, b.pwm, 1e3 * b.current_A, 1e3 * b.torque_Nm);
      }
    }

    std::vector<EfficiencySample> samples;
    std::size_t done = 0;
    for (double load : loads_Nm) {
      ex.step(fmt::format("Load {:.1f} N m: the bar is moved slowly from {:.0f} deg up to {:+.0f} deg and back.", load,
                          -sweep.range_rad * 180 / std::numbers::pi, sweep.range_rad * 180 / std::numbers::pi));
      op.set_bar_load(m, load);
      sweep_load(ex, load, sweep, [&](double t, const EfficiencySample& s) {
        samples.push_back(s);
        const double output_Nm = load * std::cos(s.output_angle_rad);
        const double eta = apparent_efficiency(s, r, kM, 0.05);
        out.append({load, t, s.output_angle_rad, s.motor_current_A, static_cast<double>(s.direction), output_Nm,
                    kM * s.motor_current_A, eta});
      });
      ex.progress(++done, loads_Nm.size(), "loads");
    }
    ex.bus().set_raw(m, "mode", 0);

    const EfficiencyAnalysis a = analyse_efficiency(samples, r, kM);
    const double static_Nm = mean(break_away_Nm);
    const double static_sd_Nm = sample_sd(break_away_Nm);

    ex.out() << "\nResults (motor-shaft torques)\n";
    ex.out() << fmt::format("  mesh efficiency, lifting : {:.3f} +/- {:.3f}\n", a.mesh_efficiency_lifting, a.mesh_efficiency_lifting_sd);
    ex.out() << fmt::format("  mesh efficiency, lowering: {:.3f} +/- {:.3f}\n", a.mesh_efficiency_lowering, a.mesh_efficiency_lowering_sd);
    ex.out() << fmt::format("  dynamic friction         : {:.3f} +/- {:.3f} mN m\n", 1e3 * a.dynamic_friction_Nm, 1e3 * a.dynamic_friction_sd_Nm);
    ex.out() << fmt::format("  static friction          : {:.3f} +/- {:.3f} mN m ({} break-aways)\n", 1e3 * static_Nm, 1e3 * static_sd_Nm, break_away_Nm.size());
    ex.out() << "  handout efficiency M_out/(r M_in) per load (lifting | lowering):\n";
    for (const LoadEfficiency& e : a.per_load) {
      ex.out() << fmt::format("    {:.1f} N m: {:.3f} +/- {:.3f} | {:.3f} +/- {:.3f}   model {:.3f}\n", e.load_amplitude_Nm,
                              e.lifting_mean, e.lifting_sd, e.lowering_mean, e.lowering_sd,
                              dry_friction_efficiency(e.load_amplitude_Nm, a.mesh_efficiency_lifting, a.dynamic_friction_Nm, r));
    }

    out.set_result("mesh_efficiency_lifting", a.mesh_efficiency_lifting, "");
    out.set_result("mesh_efficiency_lifting_sd", a.mesh_efficiency_lifting_sd, "");
    out.set_result("mesh_efficiency_lowering", a.mesh_efficiency_lowering, "");
    out.set_result("mesh_efficiency_lowering_sd", a.mesh_efficiency_lowering_sd, "");
    out.set_result("efficiency", 0.5 * (a.mesh_efficiency_lifting + a.mesh_efficiency_lowering), "");
    out.set_result("dynamic_friction_Nm", a.dynamic_friction_Nm, "Nm");
    out.set_result("dynamic_friction_sd_Nm", a.dynamic_friction_sd_Nm, "Nm");
    out.set_result("static_friction_Nm", static_Nm, "Nm");
    out.set_result("static_friction_sd_Nm", static_sd_Nm, "Nm");
    std::vector<double> per_load, lift, lift_sd, lower, lower_sd, model;
    for (const LoadEfficiency& e : a.per_load) {
      per_load.push_back(e.load_amplitude_Nm);
      lift.push_back(e.lifting_mean);
      lift_sd.push_back(e.lifting_sd);
      lower.push_back(e.lowering_mean);
      lower_sd.push_back(e.lowering_sd);
      model.push_back(dry_friction_efficiency(e.load_amplitude_Nm, a.mesh_efficiency_lifting, a.dynamic_friction_Nm, r));
    }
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
    out.mat().add_column("break_away_torque_Nm", break_away_Nm);
    out.mat().add_column("break_away_direction", break_away_direction);

    if (SimulatedBench* sim = ex.simulated()) {
      // Ground truth of the simulated module, for checking the method (never shown at a bench).
      sim->with_module(m, [&](SimulatedModule& module) {
        const ReducerParameters& truth = module.parameters().reducer;
        out.set_result("truth_mesh_efficiency", truth.mesh_efficiency, "");
        out.set_result("truth_dynamic_friction_Nm", truth.coulomb_friction_Nm, "Nm");
        out.set_result("truth_static_friction_Nm", truth.static_friction_Nm, "Nm");
      });
    }
    out.finish(RunStatus::complete);
  });
}

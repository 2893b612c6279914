// Exercise 5 (handout 5.4.2.1): size the PD of the position loop for the module with
// the 5.52 g m^2 load: closed-loop bandwidth >= 15 Hz, overshoot <= 15 %, no integral,
// sampled at 264 Hz; program it as KP, KpDivPos, KD, KdDivPos (docs/firmware.md).
// A design exercise: it computes, then checks the quantised gains on the bit-exact
// firmware + simulated plant (no bench needed). Writes summary.json for exercise 6.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>

#include <fmt/format.h>

#include "dofbox/exercise.hpp"
#include "dofbox/module_linear_model.hpp"
#include "dofbox/pd_design.hpp"
#include "dofbox/simulated_step_check.hpp"
#include "dofbox/summary_json.hpp"
#include "dofbox/transfer_function.hpp"

using namespace dofbox;

namespace {

struct EfficiencyChoice {
  double value{};
  std::string source;
};

/// --efficiency, else ex01's summary.json "efficiency", else the nominal mesh efficiency.
EfficiencyChoice choose_efficiency(double option, const std::filesystem::path& ex01_summary, double nominal) {
  if (option > 0.0) return {option, "--efficiency"};
  if (std::filesystem::exists(ex01_summary)) {
    const auto j = read_summary_json(ex01_summary);
    if (j.contains("results") && j["results"].contains("efficiency") && j["results"]["efficiency"]["value"].is_number()) {
      const double v = j["results"]["efficiency"]["value"].get<double>();
      if (v > 0.0 && v <= 1.0) return {v, ex01_summary.string()};
    }
    std::cerr << fmt::format("warning: {} has no usable results.efficiency; using the nominal\n", ex01_summary.string());
  }
  return {nominal, "nominal (data/module.toml reducer.mesh_efficiency; run ex01 or give --efficiency)"};
}

void print_metrics(const std::string& what, const StepMetrics& m, double bandwidth_Hz) {
  fmt::print("  {:<34} bandwidth {:6.2f} Hz  overshoot {:5.2f} %  rise {:6.2f} ms  settling {:6.2f} ms  "
             "ss error {:+.3g}\n",
             what, bandwidth_Hz, m.overshoot_pct, m.rise_time_s * 1e3, m.settling_time_s * 1e3, m.steady_state_error);
}

}  // namespace

int main(int argc, char** argv) {
  ExerciseCli cli("ex05_pd_design", "Exercise 5: PD design of the position loop (handout 5.4.2.1)");
  PdSpec spec;
  double load_g_m2 = 5.52;
  double efficiency_option = 0.0;
  double margin = 0.10;
  std::string ex01_summary;
  int small_step = 2, large_step = 300;
  auto& app = cli.app();
  app.add_option("--bandwidth-hz", spec.bandwidth_Hz, "closed-loop cut-off frequency, at least [Hz]")->capture_default_str();
  app.add_option("--overshoot-pct", spec.max_overshoot_pct, "overshoot on a step, at most [%]")->capture_default_str();
  app.add_option("--load-g-m2", load_g_m2, "load inertia on the output [g m^2]")->capture_default_str();
  app.add_option("--efficiency", efficiency_option, "reducer efficiency (default: ex01's summary.json, else nominal)")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--ex01-summary", ex01_summary, "ex01's summary.json (default <results>/ex01_reducer_efficiency/summary.json)");
  app.add_option("--margin", margin, "design for (1 + margin) x the bandwidth (quantisation reserve)")->capture_default_str();
  app.add_option("--small-step-counts", small_step, "verification: a step that stays linear [counts]")->capture_default_str();
  app.add_option("--large-step-counts", large_step, "verification: a step that saturates the PWM [counts]")->capture_default_str();
  if (auto code = cli.parse(argc, argv)) return *code;

  try {
    const ModuleParameters nominal = nominal_module_parameters();
    const double h = nominal.tick_period_s();
    spec.tick_period_s = h;
    const std::filesystem::path root = cli.options().out.empty() ? ResultFolder::default_root() : cli.options().out;
    const std::filesystem::path ex01 = ex01_summary.empty() ? root / "ex01_reducer_efficiency" / "summary.json" : std::filesystem::path(ex01_summary);
    const EfficiencyChoice eta = choose_efficiency(efficiency_option, ex01, nominal.reducer.mesh_efficiency);
    const double J_load = load_g_m2 * 1e-3;

    fmt::print("{}\n", cli.title());
    fmt::print("\nStep 1: plant POS/PWM with the {:.2f} g m^2 load, efficiency {:.3f} ({})\n", load_g_m2, eta.value, eta.source);
    const ModuleLinearModel model = derive_linear_model(nominal, J_load, eta.value);
    const IntegratorLag plant = model.position_per_pwm;
    fmt::print("  POS/PWM = {}   K = {:.4g} counts/(PWM s), tau = {:.4g} ms\n", plant.transfer_function().to_string(),
               plant.K, plant.tau_s * 1e3);

    fmt::print("\nStep 2: continuous design (Td = tau cancels the mechanical pole; loop Kp K / s)\n");
    const PdParameters continuous = design_pd_continuous(plant, spec);
    fmt::print("  Kp = 2 pi {:g} Hz / K = {:.4g} PWM/count, Td = {:.4g} ms\n", spec.bandwidth_Hz, continuous.Kp,
               continuous.Td_s * 1e3);
    if (is_stable_z(sampled_closed_loop(plant, continuous, h))) {
      const PdPrediction continuous_sampled = predict_pd(plant, continuous, h);
      print_metrics("same gains in the 264 Hz loop:", continuous_sampled.step, continuous_sampled.bandwidth_Hz);
    } else {
      fmt::print("  same gains in the 264 Hz loop: UNSTABLE\n");
    }

    fmt::print("\nStep 3: design for the sampled loop (ZOH plant, firmware PD, target {:.1f} Hz = {:g} Hz + {:.0f} %)\n",
               spec.bandwidth_Hz * (1.0 + margin), spec.bandwidth_Hz, margin * 100.0);
    SampledDesignOptions design_options;
    design_options.bandwidth_margin = margin;
    const PdParameters sampled = design_pd_sampled(plant, spec, design_options);
    fmt::print("  Kp = {:.4g} PWM/count, Td = {:.4g} ms (Td/tau = {:.2f})\n", sampled.Kp, sampled.Td_s * 1e3,
               sampled.Td_s / plant.tau_s);

    fmt::print("\nStep 4: quantisation (Kp = KP 2^-KpDivPos, Kp Td / h = KD 2^-KdDivPos)\n");
    const PidGains gains = quantise_pd(sampled, h);
    const PdParameters quantised = pd_from_gains(gains, h);
    fmt::print("  KP = {}, KpDivPos = {}  -> Kp = {:.6g} PWM/count ({:+.3f} %)\n", gains.KP, gains.KpDivPos,
               quantised.Kp, (quantised.Kp / sampled.Kp - 1.0) * 100.0);
    fmt::print("  KD = {}, KdDivPos = {}  -> Kp Td / h = {:.6g}, Td = {:.4g} ms ({:+.3f} %)\n", gains.KD, gains.KdDivPos,
               quantised.Kp * quantised.Td_s / h, quantised.Td_s * 1e3, (quantised.Td_s / sampled.Td_s - 1.0) * 100.0);

    fmt::print("\nStep 5: predicted closed loop of the quantised gains (linear, unit step)\n");
    const PdPrediction prediction = predict_pd(plant, quantised, h);
    print_metrics("quantised gains:", prediction.step, prediction.bandwidth_Hz);
    fmt::print("  first-order estimate from the step (63 % time): {:.2f} Hz; loop crossover {:.2f} Hz, phase margin {:.1f} deg\n",
               prediction.step.bandwidth_Hz, prediction.crossover_Hz, prediction.phase_margin_deg);
    std::string poles;
    for (const auto& p : prediction.closed_loop_poles_z) poles += fmt::format(" {:.4f}{:+.4f}j", p.real(), p.imag());
    fmt::print("  closed-loop poles (z):{}\n", poles);
    const double friction_pwm = nominal.reducer.static_friction_Nm / nominal.motor.torque_constant_Nm_per_A *
                                nominal.motor.resistance_ohm / model.volts_per_pwm;
    const double deadband_counts = friction_pwm / quantised.Kp;
    fmt::print("  dry friction: stiction ~ {:.1f} PWM -> steady-state error up to {:.2f} counts ({:.3f} deg)\n",
               friction_pwm, deadband_counts, deadband_counts / model.counts_per_output_rad * 180.0 / std::numbers::pi);

    fmt::print("\nStep 6: check on the bit-exact firmware + simulated nominal module\n");
    const double duration = 0.4;
    const FirmwareStepRun small = run_firmware_step(nominal, J_load, gains, small_step, duration);
    const FirmwareStepRun large = run_firmware_step(nominal, J_load, gains, large_step, duration);
    StepMetricOptions count_band;
    count_band.absolute_band = 1.0;
    const StepMetrics small_m = step_metrics(small.time_s, small.position_counts, 0.0, 0.0, small_step, count_band);
    const StepMetrics large_m = step_metrics(large.time_s, large.position_counts, 0.0, 0.0, large_step, count_band);
    double small_pwm_peak = 0.0;
    for (double u : small.pwm) small_pwm_peak = std::max(small_pwm_peak, std::abs(u));
    print_metrics(fmt::format("step {} counts (|PWM| <= {:.0f}):", small_step, small_pwm_peak), small_m, small_m.bandwidth_Hz);
    print_metrics(fmt::format("step {} counts ({:.0f} % saturated):", large_step, large.saturated_fraction * 100.0), large_m,
                  large_m.bandwidth_Hz);
    fmt::print("  (bandwidth here: the first-order estimate 1/(2 pi t63) of exercise 6)\n");

    // ---- results ----
    ResultFolder folder(root, cli.name(), true);
    Provenance provenance;
    provenance.bench = "simulated";
    provenance.seed = cli.options().seed;
    provenance.command_line = cli.command_line;
    ParameterSet parameters{{"bandwidth_spec_Hz", spec.bandwidth_Hz},   {"overshoot_spec_pct", spec.max_overshoot_pct},
                            {"load_inertia_kg_m2", J_load},             {"efficiency", eta.value},
                            {"efficiency_source", eta.source},          {"bandwidth_margin", margin},
                            {"small_step_counts", double(small_step)},  {"large_step_counts", double(large_step)}};
    ResultWriter out(folder,
                     {{"time", "s"},
                      {"predicted_unit_step", ""},
                      {"continuous_unit_step", ""},
                      {"small_step_position", "counts"},
                      {"small_step_pwm", "pwm"},
                      {"large_step_position", "counts"},
                      {"large_step_pwm", "pwm"}},
                     parameters, provenance);
    PdSimulationOptions tick_sim;
    tick_sim.duration_s = duration;
    tick_sim.substeps = 1;
    const SimulatedStep linear = simulate_pd_step(plant, quantised, 1.0, h, tick_sim);
    const double wc = continuous.Kp * plant.K;  // continuous design: first order, 1 - exp(-wc t)
    for (std::size_t i = 0; i < small.time_s.size() && i < linear.time_s.size(); ++i) {
      const double t = small.time_s[i];
      out.append({t, linear.position_counts[i], 1.0 - std::exp(-wc * t), small.position_counts[i], small.pwm[i],
                  large.position_counts[i], large.pwm[i]});
    }
    // Bode of the closed loops: continuous design (continuous time) and quantised (sampled).
    const auto freqs = log_frequencies(0.1, 0.5 / h, 200);
    const TransferFunction T_cont = (TransferFunction{{continuous.Kp * continuous.Td_s, continuous.Kp}, {1.0}} *
                                     plant.transfer_function()).unity_feedback();
    const TransferFunction T_z = sampled_closed_loop(plant, quantised, h);
    std::vector<double> mag_c, mag_z, phase_c, phase_z;
    for (const auto& p : bode(T_cont, freqs)) {
      mag_c.push_back(p.magnitude_dB);
      phase_c.push_back(p.phase_deg);
    }
    double prev = 0.0;
    for (std::size_t i = 0; i < freqs.size(); ++i) {
      const auto v = T_z.evaluate(std::polar(1.0, 2.0 * std::numbers::pi * freqs[i] * h));
      double ph = std::arg(v) * 180.0 / std::numbers::pi;
      if (i > 0) {
        while (ph - prev > 180.0) ph -= 360.0;
        while (ph - prev < -180.0) ph += 360.0;
      }
      prev = ph;
      mag_z.push_back(20.0 * std::log10(std::abs(v)));
      phase_z.push_back(ph);
    }
    out.mat().add_column("bode_frequency_Hz", freqs);
    out.mat().add_column("bode_continuous_dB", mag_c);
    out.mat().add_column("bode_continuous_deg", phase_c);
    out.mat().add_column("bode_sampled_dB", mag_z);
    out.mat().add_column("bode_sampled_deg", phase_z);

    out.set_result("Kp", quantised.Kp, "pwm_per_count");
    out.set_result("Td_s", quantised.Td_s, "s");
    out.set_result("KP", gains.KP, "");
    out.set_result("KpDivPos", gains.KpDivPos, "");
    out.set_result("KD", gains.KD, "");
    out.set_result("KdDivPos", gains.KdDivPos, "");
    out.set_result("tick_period_s", h, "s");
    out.set_result("continuous_Kp", continuous.Kp, "pwm_per_count");
    out.set_result("continuous_Td_s", continuous.Td_s, "s");
    out.set_result("sampled_design_Kp", sampled.Kp, "pwm_per_count");
    out.set_result("sampled_design_Td_s", sampled.Td_s, "s");
    out.set_result("predicted_bandwidth_hz", prediction.bandwidth_Hz, "Hz");
    out.set_result("predicted_first_order_bandwidth_hz", prediction.step.bandwidth_Hz, "Hz");
    out.set_result("predicted_overshoot_pct", prediction.step.overshoot_pct, "%");
    out.set_result("predicted_rise_time_s", prediction.step.rise_time_s, "s");
    out.set_result("predicted_settling_time_s", prediction.step.settling_time_s, "s");
    out.set_result("predicted_steady_state_error", prediction.step.steady_state_error, "");
    out.set_result("predicted_phase_margin_deg", prediction.phase_margin_deg, "deg");
    out.set_result("predicted_friction_deadband_counts", deadband_counts, "counts");
    out.set_result("plant_K", plant.K, "counts_per_pwm_s");
    out.set_result("plant_tau_s", plant.tau_s, "s");
    out.set_result("plant_numerator", plant.transfer_function().numerator(), "counts_per_pwm");
    out.set_result("plant_denominator", plant.transfer_function().denominator(), "");
    out.set_result("efficiency", eta.value, "");
    out.set_result("load_inertia_kg_m2", J_load, "kg_m2");
    out.set_result("verify_small_overshoot_pct", small_m.overshoot_pct, "%");
    out.set_result("verify_small_bandwidth_hz", small_m.bandwidth_Hz, "Hz");
    out.set_result("verify_large_overshoot_pct", large_m.overshoot_pct, "%");
    out.set_result("verify_large_bandwidth_hz", large_m.bandwidth_Hz, "Hz");
    out.set_result("verify_large_saturated_fraction", large.saturated_fraction, "");
    out.finish(RunStatus::complete);
    fmt::print("\ndone: results in {}\n", folder.directory().string());
    return 0;
  } catch (const SpecError& e) {
    std::cerr << cli.name() << ": error: the spec cannot be met: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << cli.name() << ": error: " << e.what() << "\n";
    return 1;
  }
}

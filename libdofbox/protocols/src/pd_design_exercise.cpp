#include "dofbox/protocols/pd_design_exercise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/results/summary_json.hpp"

namespace dofbox {

namespace {

void print_metrics(std::ostream& out, const std::string& what, const StepMetrics& m, double bandwidth_Hz) {
  fmt::print(out,
             "  {:<34} bandwidth {:6.2f} Hz  overshoot {:5.2f} %  rise {:6.2f} ms  settling {:6.2f} ms  "
             "ss error {:+.3g}\n",
             what, bandwidth_Hz, m.overshoot_pct, m.rise_time_s * 1e3, m.settling_time_s * 1e3, m.steady_state_error);
}

}  // namespace

PdDesignRun run_pd_design(std::ostream& out, const std::function<void(const std::string&)>& step,
                          const PdDesignProtocol& protocol, const EfficiencyChoice& efficiency) {
  const ModuleParameters nominal = nominal_module_parameters();
  PositionLoopDesignInputs inputs = protocol.design;
  inputs.efficiency = efficiency.value;
  const double load_g_m2 = inputs.load_inertia_kg_m2 * 1e3;
  const double margin = inputs.bandwidth_margin;
  const PdSpec& spec = inputs.spec;

  PdDesignRun run;
  run.spec = spec;
  run.efficiency_source = efficiency.source;
  try {
    run.design = design_position_loop(nominal, inputs);
  } catch (const SpecError& e) {
    throw SpecError(e.requirement(), e.required(), e.achievable(), fmt::format("the spec cannot be met: {}", e.what()));
  }
  const PositionLoopDesign& d = run.design;
  const double h = d.tick_period_s;
  const IntegratorLag& plant = d.plant;

  step(fmt::format("plant POS/PWM with the {:.2f} g m^2 load, efficiency {:.3f} ({})", load_g_m2, efficiency.value,
                   efficiency.source));
  fmt::print(out, "  POS/PWM = {}   K = {:.4g} counts/(PWM s), tau = {:.4g} ms\n", plant.transfer_function().to_string(),
             plant.K, plant.tau_s * 1e3);

  step("continuous design (Td = tau cancels the mechanical pole; loop Kp K / s)");
  fmt::print(out, "  Kp = 2 pi {:g} Hz / K = {:.4g} PWM/count, Td = {:.4g} ms\n", spec.bandwidth_Hz, d.continuous.Kp,
             d.continuous.Td_s * 1e3);
  if (d.continuous_sampled) {
    print_metrics(out, "same gains in the 264 Hz loop:", d.continuous_sampled->step, d.continuous_sampled->bandwidth_Hz);
  } else {
    fmt::print(out, "  same gains in the 264 Hz loop: UNSTABLE\n");
  }

  step(fmt::format("design for the sampled loop (ZOH plant, firmware PD, target {:.1f} Hz = {:g} Hz + {:.0f} %)",
                   spec.bandwidth_Hz * (1.0 + margin), spec.bandwidth_Hz, margin * 100.0));
  fmt::print(out, "  Kp = {:.4g} PWM/count, Td = {:.4g} ms (Td/tau = {:.2f})\n", d.sampled.Kp, d.sampled.Td_s * 1e3,
             d.sampled.Td_s / plant.tau_s);

  step("quantisation (Kp = KP 2^-KpDivPos, Kp Td / h = KD 2^-KdDivPos)");
  fmt::print(out, "  KP = {}, KpDivPos = {}  -> Kp = {:.6g} PWM/count ({:+.3f} %)\n", d.gains.KP, d.gains.KpDivPos,
             d.quantised.Kp, (d.quantised.Kp / d.sampled.Kp - 1.0) * 100.0);
  fmt::print(out, "  KD = {}, KdDivPos = {}  -> Kp Td / h = {:.6g}, Td = {:.4g} ms ({:+.3f} %)\n", d.gains.KD,
             d.gains.KdDivPos, d.quantised.Kp * d.quantised.Td_s / h, d.quantised.Td_s * 1e3,
             (d.quantised.Td_s / d.sampled.Td_s - 1.0) * 100.0);

  step("predicted closed loop of the quantised gains (linear, unit step)");
  const PdPrediction& prediction = d.prediction;
  print_metrics(out, "quantised gains:", prediction.step, prediction.bandwidth_Hz);
  fmt::print(out, "  the spec's bandwidth (-3 dB of the closed loop): {:.2f} Hz predicted, spec >= {:g} Hz: {}\n",
             prediction.bandwidth_Hz, spec.bandwidth_Hz, prediction.bandwidth_Hz >= spec.bandwidth_Hz ? "met" : "NOT met");
  fmt::print(out,
             "  first-order estimate from the step, 1/(2 pi t63): {:.2f} Hz (exercise 6's reading of a step; not the "
             "spec's -3 dB, and lower for a loop whose step is not first order)\n",
             prediction.step.bandwidth_Hz);
  fmt::print(out, "  loop crossover {:.2f} Hz, phase margin {:.1f} deg\n", prediction.crossover_Hz,
             prediction.phase_margin_deg);
  std::string poles;
  for (const auto& p : prediction.closed_loop_poles_z) poles += fmt::format(" {:.4f}{:+.4f}j", p.real(), p.imag());
  fmt::print(out, "  closed-loop poles (z):{}\n", poles);
  fmt::print(out, "  dry friction: stiction ~ {:.1f} PWM -> steady-state error up to {:.2f} counts ({:.3f} deg)\n",
             d.stiction_pwm, d.friction_deadband_counts,
             d.friction_deadband_counts / d.model.counts_per_output_rad * 180.0 / std::numbers::pi);

  step("check on the bit-exact firmware + simulated nominal module");
  const double J_load = inputs.load_inertia_kg_m2;
  run.small = run_firmware_step(nominal, J_load, d.gains, protocol.small_step_counts, protocol.verify_s);
  run.large = run_firmware_step(nominal, J_load, d.gains, protocol.large_step_counts, protocol.verify_s);
  StepMetricOptions count_band;
  count_band.absolute_band = 1.0;
  run.small_metrics = step_metrics(run.small.time_s, run.small.position_counts, 0.0, 0.0, protocol.small_step_counts, count_band);
  run.large_metrics = step_metrics(run.large.time_s, run.large.position_counts, 0.0, 0.0, protocol.large_step_counts, count_band);
  double small_pwm_peak = 0.0;
  for (double u : run.small.pwm) small_pwm_peak = std::max(small_pwm_peak, std::abs(u));
  print_metrics(out, fmt::format("step {} counts (|PWM| <= {:.0f}):", protocol.small_step_counts, small_pwm_peak),
                run.small_metrics, run.small_metrics.bandwidth_Hz);
  print_metrics(out,
                fmt::format("step {} counts ({:.0f} % saturated):", protocol.large_step_counts,
                            run.large.saturated_fraction * 100.0),
                run.large_metrics, run.large_metrics.bandwidth_Hz);
  fmt::print(out,
             "  (bandwidth of a step: the first-order estimate 1/(2 pi t63) of exercise 6. The {}-count step is read "
             "by a 1-count encoder and ends in the friction dead band: quantisation makes it slower, and its "
             "settling band (+/-1 count) can be entered before the 90 % of its rise)\n",
             protocol.small_step_counts);
  // The spec's -3 dB, measured: the bit-exact firmware (encoder counts, fixed-point PD,
  // integer PWM and its limit) on the plant the design is for - the nominal module
  // without dry friction and backlash, which no linear design can place.
  ModuleParameters linear_module = nominal;
  linear_module.reducer.coulomb_friction_Nm = 0.0;
  linear_module.reducer.static_friction_Nm = 0.0;
  linear_module.reducer.backlash_rad = 0.0;
  linear_module.reducer.backlash_eccentricity = 0.0;
  run.sweep = sweep_firmware_bandwidth(linear_module, J_load, d.gains, protocol.sweep_amplitude_counts);
  run.sweep_full_module = sweep_firmware_bandwidth(nominal, J_load, d.gains, protocol.sweep_amplitude_counts);
  const auto sweep_line = [&](const char* what, const FirmwareSweep& sw) {
    fmt::print(out,
               "  sine sweep of +/-{} counts, firmware on {} ({} frequencies, peak gain {:.2f}, PWM clamped on {:.0f} "
               "% of ticks at most): -3 dB at {}\n",
               sw.amplitude_counts, what, sw.points.size(), sw.peak_gain, sw.max_saturated_fraction * 100.0,
               sw.bandwidth_Hz > 0.0 ? fmt::format("{:.2f} Hz", sw.bandwidth_Hz) : std::string("not reached"));
  };
  sweep_line("the module without dry friction and backlash", run.sweep);
  sweep_line("the full nominal module", run.sweep_full_module);
  fmt::print(out, "  the spec's bandwidth (-3 dB) on the firmware: {:.2f} Hz, spec >= {:g} Hz: {}\n", run.sweep.bandwidth_Hz,
             spec.bandwidth_Hz, run.sweep.bandwidth_Hz >= spec.bandwidth_Hz ? "met" : "NOT met");
  if (run.sweep.bandwidth_Hz < spec.bandwidth_Hz) {
    // Not a failed check of the numbers (the result line counts those): the design's
    // reserve for quantisation is smaller than what the encoder and the integer PD lose.
    fmt::print(out,
               "  -> these gains miss the spec on the firmware: the design's quantisation reserve (--margin {:.2f}) is "
               "smaller than what the firmware loses; a larger --margin designs for more. A finding about the design "
               "for your discussion, not a failed plausibility check.\n",
               margin);
  }
  fmt::print(out,
             "  (with dry friction and backlash a +/-{}-count sine loses amplitude in the dead band at every "
             "reversal: the full module reads lower, as its small step does; a larger amplitude clamps the PWM "
             "through the D term)\n",
             protocol.sweep_amplitude_counts);

  PdSimulationOptions tick_sim;
  tick_sim.duration_s = protocol.verify_s;
  tick_sim.substeps = 1;
  run.linear_unit_step = simulate_pd_step(plant, d.quantised, 1.0, h, tick_sim);
  return run;
}

std::vector<CsvColumn> pd_design_columns() {
  return {{"time", "s"},
          {"predicted_unit_step", ""},
          {"continuous_unit_step", ""},
          {"small_step_position", "counts"},
          {"small_step_pwm", "pwm"},
          {"large_step_position", "counts"},
          {"large_step_pwm", "pwm"}};
}

ParameterSet pd_design_parameters(const PdDesignProtocol& p, const EfficiencyChoice& efficiency) {
  return ParameterSet{{"bandwidth_spec_Hz", p.design.spec.bandwidth_Hz},
                      {"overshoot_spec_pct", p.design.spec.max_overshoot_pct},
                      {"load_inertia_kg_m2", p.design.load_inertia_kg_m2},
                      {"efficiency", efficiency.value},
                      {"efficiency_source", efficiency.source},
                      {"bandwidth_margin", p.design.bandwidth_margin},
                      {"small_step_counts", double(p.small_step_counts)},
                      {"large_step_counts", double(p.large_step_counts)}};
}

void check_pd_design(Plausibility& p, const PdDesignRun& run) {
  const PositionLoopDesign& d = run.design;
  const PdPrediction& prediction = d.prediction;
  p.positive_at_most("efficiency", d.model.efficiency, 1.0, "", "reducer efficiency designed on (a gear cannot gain power)");
  p.positive_at_most("plant_K", d.plant.K, 1e9, "counts/(PWM s)", "gain of the plant designed on");
  p.positive_at_most("plant_tau_s", d.plant.tau_s, 10.0, "s", "time constant of the plant designed on");
  p.within("predicted_bandwidth_hz", prediction.bandwidth_Hz, run.spec.bandwidth_Hz, 0.5 / d.tick_period_s, "Hz",
           fmt::format("-3 dB bandwidth of the sampled loop: at least the spec {:g} Hz, below Nyquist",
                       run.spec.bandwidth_Hz));
  p.within("predicted_overshoot_pct", prediction.step.overshoot_pct, 0.0, run.spec.max_overshoot_pct + 1e-9, "%",
           fmt::format("overshoot of the unit step: at most the spec {:g} %", run.spec.max_overshoot_pct));
  p.within("predicted_phase_margin_deg", prediction.phase_margin_deg, 0.0, 180.0, "deg",
           "phase margin of the sampled loop (a stable loop has a positive one)");
  double largest_pole = 0.0;
  for (const auto& z : prediction.closed_loop_poles_z) largest_pole = std::max(largest_pole, std::abs(z));
  p.check("stable", !prediction.closed_loop_poles_z.empty() && largest_pole < 1.0,
          fmt::format("largest closed-loop pole |z| = {:.4f} (inside the unit circle: stable)", largest_pole));
  p.within("predicted_friction_deadband_counts", d.friction_deadband_counts, 0.0, 1400.0, "counts",
           "steady-state dead band from dry friction (not negative, within the range)");
  // A second method for the predicted -3 dB: the sweep on the bit-exact firmware. Whether
  // it meets the spec is printed and recorded (verify_sweep_meets_spec), a finding about
  // the design, not a check of the numbers.
  p.within("verify_sweep_bandwidth_hz", run.sweep.bandwidth_Hz, prediction.bandwidth_Hz * (1.0 - kVerifySweepTolerance),
           prediction.bandwidth_Hz * (1.0 + kVerifySweepTolerance), "Hz",
           fmt::format("-3 dB bandwidth of a +/-{}-count sine sweep, the bit-exact firmware on the nominal module "
                       "without dry friction and backlash, within {:.0f} % of the linear prediction {:.3g} Hz (a "
                       "second method)",
                       run.sweep.amplitude_counts, kVerifySweepTolerance * 100.0, prediction.bandwidth_Hz));
  p.within("verify_sweep_saturated_fraction", run.sweep.max_saturated_fraction, 0.0, 0.0, "",
           "the sweep stays linear: no tick with the PWM clamped");
  const double predicted = prediction.step.bandwidth_Hz;
  const double verified = run.small_metrics.bandwidth_Hz;
  p.within("verify_small_bandwidth_hz", verified, predicted / kVerifyBandwidthFactor, predicted * kVerifyBandwidthFactor,
           "Hz",
           fmt::format("first-order bandwidth of the small step on the bit-exact firmware + simulated module, within "
                       "a factor {:g} of the linear prediction {:.3g} Hz (a second method)",
                       kVerifyBandwidthFactor, predicted));
}

void write_pd_design_results(ResultWriter& out, const PdDesignRun& run) {
  const PositionLoopDesign& d = run.design;
  const IntegratorLag& plant = d.plant;
  const double wc = d.continuous.Kp * plant.K;  // continuous design: first order, 1 - exp(-wc t)
  const SimulatedStep& linear = run.linear_unit_step;
  for (std::size_t i = 0; i < run.small.time_s.size() && i < linear.time_s.size(); ++i) {
    const double t = run.small.time_s[i];
    out.append({t, linear.position_counts[i], 1.0 - std::exp(-wc * t), run.small.position_counts[i], run.small.pwm[i],
                run.large.position_counts[i], run.large.pwm[i]});
  }
  out.mat().add_column("bode_frequency_Hz", d.bode.frequency_Hz);
  out.mat().add_column("bode_continuous_dB", d.bode.continuous_dB);
  out.mat().add_column("bode_continuous_deg", d.bode.continuous_deg);
  out.mat().add_column("bode_sampled_dB", d.bode.sampled_dB);
  out.mat().add_column("bode_sampled_deg", d.bode.sampled_deg);

  const PdPrediction& prediction = d.prediction;
  out.set_result("Kp", d.quantised.Kp, "pwm_per_count");
  out.set_result("Td_s", d.quantised.Td_s, "s");
  out.set_result("KP", d.gains.KP, "");
  out.set_result("KpDivPos", d.gains.KpDivPos, "");
  out.set_result("KD", d.gains.KD, "");
  out.set_result("KdDivPos", d.gains.KdDivPos, "");
  out.set_result("tick_period_s", d.tick_period_s, "s");
  out.set_result("continuous_Kp", d.continuous.Kp, "pwm_per_count");
  out.set_result("continuous_Td_s", d.continuous.Td_s, "s");
  out.set_result("sampled_design_Kp", d.sampled.Kp, "pwm_per_count");
  out.set_result("sampled_design_Td_s", d.sampled.Td_s, "s");
  out.set_result("predicted_bandwidth_hz", prediction.bandwidth_Hz, "Hz");
  out.set_result("predicted_first_order_bandwidth_hz", prediction.step.bandwidth_Hz, "Hz");
  out.set_result("predicted_overshoot_pct", prediction.step.overshoot_pct, "%");
  out.set_result("predicted_rise_time_s", prediction.step.rise_time_s, "s");
  out.set_result("predicted_settling_time_s", prediction.step.settling_time_s, "s");
  out.set_result("predicted_steady_state_error", prediction.step.steady_state_error, "");
  out.set_result("predicted_phase_margin_deg", prediction.phase_margin_deg, "deg");
  out.set_result("predicted_friction_deadband_counts", d.friction_deadband_counts, "counts");
  out.set_result("plant_K", plant.K, "counts_per_pwm_s");
  out.set_result("plant_tau_s", plant.tau_s, "s");
  out.set_result("plant_numerator", plant.transfer_function().numerator(), "counts_per_pwm_s");
  out.set_result("plant_denominator", plant.transfer_function().denominator(), "");
  out.set_result("efficiency", d.model.efficiency, "");
  out.set_result("load_inertia_kg_m2", d.model.load_inertia_kg_m2, "kg_m2");
  out.set_result("verify_small_overshoot_pct", run.small_metrics.overshoot_pct, "%");
  out.set_result("verify_small_bandwidth_hz", run.small_metrics.bandwidth_Hz, "Hz");
  out.set_result("verify_large_overshoot_pct", run.large_metrics.overshoot_pct, "%");
  out.set_result("verify_large_bandwidth_hz", run.large_metrics.bandwidth_Hz, "Hz");
  out.set_result("verify_large_saturated_fraction", run.large.saturated_fraction, "");
  out.set_result("verify_sweep_bandwidth_hz", run.sweep.bandwidth_Hz, "Hz");
  out.set_result("verify_sweep_amplitude_counts", run.sweep.amplitude_counts, "counts");
  out.set_result("verify_sweep_peak_gain", run.sweep.peak_gain, "");
  out.set_result("verify_sweep_meets_spec", run.sweep.bandwidth_Hz >= run.spec.bandwidth_Hz ? 1.0 : 0.0, "");
  out.set_result("verify_sweep_full_module_bandwidth_hz", run.sweep_full_module.bandwidth_Hz, "Hz");
  std::vector<double> sweep_f, sweep_gain;
  for (const FirmwareSinePoint& point : run.sweep.points) {
    sweep_f.push_back(point.frequency_Hz);
    sweep_gain.push_back(point.gain);
  }
  out.mat().add_column("sweep_frequency_Hz", sweep_f);
  out.mat().add_column("sweep_gain", sweep_gain);
  check_pd_design(out.plausibility(), run);
  out.finish(RunStatus::complete);
}

}  // namespace dofbox

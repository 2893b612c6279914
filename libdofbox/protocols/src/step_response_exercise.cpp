#include "dofbox/protocols/step_response_exercise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/analysis/step_metrics.hpp"
#include "dofbox/base/errors.hpp"
#include "dofbox/bus/module_commands.hpp"
#include "dofbox/lab/bus_trace.hpp"
#include "dofbox/results/summary_json.hpp"

namespace dofbox {

namespace {

double result(const nlohmann::json& j, const char* key) {
  if (!j.contains("results") || !j["results"].contains(key)) throw Error(fmt::format("ex05 summary: no result '{}'", key));
  const nlohmann::json& entry = j["results"][key];
  if (!entry.is_object() || !entry.contains("value") || !entry["value"].is_number()) {
    std::string found = (entry.is_object() && entry.contains("value") ? entry["value"] : entry).dump();
    if (found.size() > 60) found = found.substr(0, 57) + "...";
    throw Error(fmt::format("ex05 summary: result '{}' is not a number (found {})", key, found));
  }
  return entry["value"].get<double>();
}

}  // namespace

StepResponseDesign load_step_response_design(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    throw Error(fmt::format("{} not found: run ex05_pd_design first (same --out), or give --ex05-summary",
                            path.string()));
  }
  const auto j = read_summary_json(path);
  StepResponseDesign d;
  d.source = path.string();
  d.gains.KP = static_cast<std::uint16_t>(result(j, "KP"));
  d.gains.KpDivPos = static_cast<std::uint8_t>(result(j, "KpDivPos"));
  d.gains.KD = static_cast<std::uint16_t>(result(j, "KD"));
  d.gains.KdDivPos = static_cast<std::uint8_t>(result(j, "KdDivPos"));
  d.tick_period_s = result(j, "tick_period_s");
  d.plant = {result(j, "plant_K"), result(j, "plant_tau_s")};
  d.predicted_bandwidth_Hz = result(j, "predicted_bandwidth_hz");
  d.predicted_first_order_Hz = result(j, "predicted_first_order_bandwidth_hz");
  d.predicted_overshoot_pct = result(j, "predicted_overshoot_pct");
  d.predicted_rise_time_s = result(j, "predicted_rise_time_s");
  d.predicted_steady_state_error = result(j, "predicted_steady_state_error");
  return d;
}

StepResponseProtocol StepResponseProtocol::handout(bool quick) {
  StepResponseProtocol p;
  if (quick) p.amplitudes_counts = {3, 30, 300};
  return p;
}

void StepResponseProtocol::validate() const {
  for (int a : amplitudes_counts) {
    if (a <= 0 || a > 1400) throw RangeError(fmt::format("--amplitudes-counts: {} must be in 1..1400", a));
  }
}

std::vector<CsvColumn> step_response_columns() {
  return {{"amplitude", "counts"}, {"time", "s"},        {"tick_time", "s"},        {"setpoint", "counts"},
          {"position", "counts"},  {"pwm", "pwm"},       {"predicted_linear", "counts"},
          {"predicted_saturating", "counts"}};
}

ParameterSet step_response_parameters(const StepResponseProtocol& p, const StepResponseDesign& d) {
  return ParameterSet{{"load_inertia_kg_m2", p.load_inertia_kg_m2}, {"KP", double(d.gains.KP)},
                      {"KpDivPos", double(d.gains.KpDivPos)},       {"KD", double(d.gains.KD)},
                      {"KdDivPos", double(d.gains.KdDivPos)},       {"record_s", p.record_s},
                      {"gains_source", d.source}};
}

void check_step_response(Plausibility& p, const std::vector<StepResponseMeasurement>& measured,
                         const StepResponseDesign& d, const StepResponseProtocol& protocol, double rad_per_count) {
  const double nyquist_Hz = 0.5 / d.tick_period_s;
  const double full_speed = kRiseTimePlantFactor * d.plant.K * 127.0;  // counts/s, at most
  for (const StepResponseMeasurement& r : measured) {
    const int a = r.amplitude_counts;
    const std::string n = fmt::format("step{}", a);
    p.within(n + "_bandwidth_hz", r.bandwidth_Hz, 1e-9, nyquist_Hz, "Hz",
             fmt::format("first-order bandwidth of the {}-count step: positive, below Nyquist", a));
    p.within(n + "_overshoot_pct", r.overshoot_pct, 0.0, 100.0, "%",
             fmt::format("overshoot of the {}-count step (beyond 100 % the loop is near instability)", a));
    // The rise time spans 80 % of the response's own travel, which may be up to one
    // count short of the command at each end (a friction deadband of a count, ex05).
    const double fastest_s = 0.8 * std::max(1.0, a - 2.0) / full_speed;
    if (!std::isfinite(r.rise_time_s)) {
      p.check(n + "_rise_time_s", false,
              fmt::format("the {}-count step never rose towards its setpoint within {:g} s (stuck by "
                          "friction, or a wrong setpoint)",
                          a, protocol.record_s));
    } else {
      p.within(n + "_rise_time_s", r.rise_time_s, fastest_s, protocol.record_s, "s",
               fmt::format("rise time of the {}-count step: within the recording and not faster than 80 % of it at "
                           "full PWM with a plant {:g} x ex05's ({:.3g} ms)",
                           a, kRiseTimePlantFactor, fastest_s * 1e3));
    }
    const double sse_counts = r.steady_state_error_rad / rad_per_count;
    const double allowed = std::max(3.0, 0.1 * a);
    p.within(n + "_steady_state_error_counts", sse_counts, -allowed, allowed, "counts",
             fmt::format("steady-state deviation of the {}-count step: a PD with dry friction stops within a few "
                         "counts of the setpoint",
                         a));
  }
  if (!measured.empty()) {
    const auto smallest = std::min_element(measured.begin(), measured.end(), [](const auto& x, const auto& y) {
      return x.amplitude_counts < y.amplitude_counts;
    });
    const double predicted = d.predicted_first_order_Hz;
    const double f = kSmallStepBandwidthFactor;
    p.within("smallest_step_vs_ex05", smallest->bandwidth_Hz, predicted / f, predicted * f, "Hz",
             fmt::format("bandwidth of the {}-count step within a factor {:g} of ex05's linear prediction {:.3g} Hz",
                         smallest->amplitude_counts, f, predicted));
  }
}

std::vector<StepResponseMeasurement> run_step_response_exercise(const ProtocolContext& context, ResultWriter& res,
                                                                std::uint8_t a, const StepResponseDesign& d,
                                                                const StepResponseProtocol& protocol) {
  protocol.validate();
  ModuleBus& bus = context.bus;
  std::ostream& out = context.out;
  const PdParameters pd = pd_from_gains(d.gains, d.tick_period_s);
  const double kd_tick = pd.Kp * pd.Td_s / d.tick_period_s;
  const double rad_per_count = bus.map().at("position_setpoint").scale;
  const double record_s = protocol.record_s;
  const std::vector<int>& amplitudes = protocol.amplitudes_counts;
  fmt::print(out, "gains from {}: KP {} KpDivPos {} KD {} KdDivPos {} (Kp {:.4g} PWM/count, Td {:.4g} ms)\n", d.source,
             d.gains.KP, d.gains.KpDivPos, d.gains.KD, d.gains.KdDivPos, pd.Kp, pd.Td_s * 1e3);

  context.step(fmt::format("pin the {:.2f} g m^2 load on module 0x{:02X}", protocol.load_inertia_kg_m2 * 1e3, a));
  context.bench_operator.attach_inertia(a, protocol.load_inertia_kg_m2);
  context.step("program the PD and hold the present position");
  set_mode(bus, a, ControlMode::off);
  bus.set_raw(a, "encoder_zero", 1);  // position 0 here
  enter_position_mode(bus, a, d.gains);
  context.wait(0.3);

  const RegisterInfo& setpoint_reg = bus.map().at("position_setpoint");
  std::vector<StepResponseMeasurement> measured;
  std::vector<double> p_ov, p_rise, p_bw, p_sse;
  fmt::print(out, "\n{:>8} {:>8} | {:>22} | {:>22} | {:>22} | {:>10} {:>6}\n", "step", "", "overshoot % meas/lin/sat",
             "rise ms meas/lin/sat", "bandwidth Hz meas/lin/sat", "ss err cnt", "sat %");
  std::size_t index = 0;
  for (int amplitude : amplitudes) {
    context.report_progress(index++, amplitudes.size(), "steps");
    const int start = -amplitude / 2;
    const int target = start + amplitude;
    context.step(fmt::format("step {} -> {} counts ({:.2f} deg)", start, target,
                             amplitude * rad_per_count * 180.0 / std::numbers::pi));
    bus.set_raw(a, "position_setpoint", start);
    context.wait(protocol.hold_s);
    const double start_position = static_cast<double>(bus.get_raw(a, "encoder_position"));
    const double pwm_before = static_cast<double>(bus.get_raw(a, "applied_pwm"));
    const CycleWrite w{a, &setpoint_reg, target};
    const BusTrace trace = record_after_write(context, a, std::span(&w, 1), record_s);
    const auto ticks = per_tick(trace);
    const double expected_kick = std::min(127.0, (pd.Kp + kd_tick) * amplitude);
    const std::int64_t t0 = first_reacting_tick(ticks, trace.samples.front().tick, pwm_before, +1, 0.5 * expected_kick);

    // Predictions on the firmware's time base (t = 0 at the reacting tick), from where
    // the module actually rests (dry friction may leave it a count short).
    PdSimulationOptions lin;
    lin.duration_s = record_s + 0.05;
    lin.substeps = 1;
    const double travel = target - start_position;
    const SimulatedStep linear = simulate_pd_step(d.plant, pd, travel, d.tick_period_s, lin);
    PdSimulationOptions satur = lin;
    satur.clamp_pwm = true;
    const SimulatedStep saturating = simulate_firmware_step(d.plant, d.gains, travel, d.tick_period_s, satur);
    auto predicted = [&](const SimulatedStep& s, std::int64_t k) {
      if (k < 0) return start_position;
      const auto i = static_cast<std::size_t>(std::min<std::int64_t>(k, static_cast<std::int64_t>(s.time_s.size()) - 1));
      return start_position + s.position_counts[i];
    };
    std::vector<double> tt, tc, y, yc;
    std::size_t saturated = 0, counted = 0;
    for (const auto& s : ticks) {
      tt.push_back(static_cast<double>(s.tick - t0) * d.tick_period_s);  // firmware time base
      y.push_back(s.position_counts);
      if (s.tick >= t0) {
        ++counted;
        if (std::abs(s.pwm) >= 127.0) ++saturated;
      }
    }
    for (const auto& s : trace.samples) {
      const double tclk = s.time_s - trace.write_time_s;
      tc.push_back(tclk);
      yc.push_back(s.position_counts);
      res.append({double(amplitude), tclk, static_cast<double>(s.tick - t0) * d.tick_period_s, double(target),
                  s.position_counts, s.pwm, predicted(linear, s.tick - t0), predicted(saturating, s.tick - t0)});
    }
    StepMetricOptions o;
    o.absolute_band = 1.0;
    const StepMetrics m = step_metrics(tt, y, 0.0, start_position, target, o);
    const StepMetrics mc = step_metrics(tc, yc, 0.0, start_position, target, o);
    const StepMetrics ms = step_metrics(saturating.time_s, saturating.position_counts, 0.0, 0.0, travel, o);
    StepResponseMeasurement r;
    r.amplitude_counts = amplitude;
    r.overshoot_pct = m.overshoot_pct;
    r.rise_time_s = m.rise_time_s;
    r.bandwidth_Hz = m.bandwidth_Hz;
    r.bandwidth_clock_Hz = mc.bandwidth_Hz;
    r.settling_time_s = m.settling_time_s;
    r.steady_state_error_rad = m.steady_state_error * rad_per_count;
    r.saturated_fraction = counted ? double(saturated) / double(counted) : 0.0;
    r.saturating_overshoot_pct = ms.overshoot_pct;
    r.saturating_rise_time_s = ms.rise_time_s;
    r.saturating_bandwidth_Hz = ms.bandwidth_Hz;
    r.saturating_steady_state_error_rad = ms.steady_state_error * rad_per_count;
    fmt::print(out,
               "{:>8} {:>8} | {:6.1f} {:6.1f} {:6.1f}   | {:6.1f} {:6.1f} {:6.1f}   | {:6.2f} {:6.2f} {:6.2f}   | "
               "{:>10.2f} {:>6.0f}\n",
               amplitude, "counts", m.overshoot_pct, d.predicted_overshoot_pct, ms.overshoot_pct, m.rise_time_s * 1e3,
               d.predicted_rise_time_s * 1e3, ms.rise_time_s * 1e3, m.bandwidth_Hz, d.predicted_first_order_Hz,
               ms.bandwidth_Hz, m.steady_state_error, r.saturated_fraction * 100.0);
    measured.push_back(r);
    // ex05's linear predictions are amplitude-free, except the steady-state error.
    p_ov.push_back(d.predicted_overshoot_pct);
    p_rise.push_back(d.predicted_rise_time_s);
    p_bw.push_back(d.predicted_first_order_Hz);
    p_sse.push_back(d.predicted_steady_state_error * amplitude * rad_per_count);
  }
  context.report_progress(amplitudes.size(), amplitudes.size(), "steps");
  fmt::print(out, "(meas: this module; lin: ex05's linear prediction; sat: same plant with the integer PD and the PWM limit)\n");
  fmt::print(out, "predicted -3 dB bandwidth of the sampled loop: {:.2f} Hz (first-order estimate of its step: {:.2f} Hz)\n",
             d.predicted_bandwidth_Hz, d.predicted_first_order_Hz);
  set_mode(bus, a, ControlMode::off);

  auto column = [&](auto member) {
    std::vector<double> v;
    for (const auto& r : measured) v.push_back(static_cast<double>(r.*member));
    return v;
  };
  res.set_result("amplitude_counts", column(&StepResponseMeasurement::amplitude_counts), "counts");
  res.set_result("overshoot_pct", column(&StepResponseMeasurement::overshoot_pct), "%");
  res.set_result("rise_time_s", column(&StepResponseMeasurement::rise_time_s), "s");
  res.set_result("bandwidth_hz", column(&StepResponseMeasurement::bandwidth_Hz), "Hz");
  res.set_result("bandwidth_clock_hz", column(&StepResponseMeasurement::bandwidth_clock_Hz), "Hz");
  res.set_result("settling_time_s", column(&StepResponseMeasurement::settling_time_s), "s");
  res.set_result("steady_state_error", column(&StepResponseMeasurement::steady_state_error_rad), "rad");
  res.set_result("saturated_fraction", column(&StepResponseMeasurement::saturated_fraction), "");
  res.set_result("predicted_overshoot_pct", p_ov, "%");
  res.set_result("predicted_rise_time_s", p_rise, "s");
  res.set_result("predicted_bandwidth_hz", p_bw, "Hz");
  res.set_result("predicted_bandwidth_3db_hz", d.predicted_bandwidth_Hz, "Hz");
  res.set_result("predicted_steady_state_error", p_sse, "rad");
  res.set_result("saturating_overshoot_pct", column(&StepResponseMeasurement::saturating_overshoot_pct), "%");
  res.set_result("saturating_rise_time_s", column(&StepResponseMeasurement::saturating_rise_time_s), "s");
  res.set_result("saturating_bandwidth_hz", column(&StepResponseMeasurement::saturating_bandwidth_Hz), "Hz");
  res.set_result("saturating_steady_state_error", column(&StepResponseMeasurement::saturating_steady_state_error_rad), "rad");
  check_step_response(res.plausibility(), measured, d, protocol, rad_per_count);
  res.finish(RunStatus::complete);
  return measured;
}

}  // namespace dofbox

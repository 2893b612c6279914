// Exercise 6 (handout 5.4.2.2): program exercise 5's PD into the module carrying the
// 5.52 g m^2 load, apply position steps from small to large through the bus, record
// the encoder at the bus rate and compare overshoot, rise time, first-order bandwidth
// and steady-state deviation with the predictions: ex05's linear ones, and the same
// plant with the firmware's integer PD and PWM limits (saturation).
#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "dofbox/bus_trace.hpp"
#include "dofbox/exercise.hpp"
#include "dofbox/pd_design.hpp"
#include "dofbox/step_metrics.hpp"
#include "dofbox/summary_json.hpp"

using namespace dofbox;

namespace {

struct Design {
  PidGains gains;
  IntegratorLag plant;
  double h{1.0 / 264.0};
  double predicted_bandwidth_Hz{};        // -3 dB, sampled loop
  double predicted_first_order_Hz{};      // 63 % time of the unit step
  double predicted_overshoot_pct{};
  double predicted_rise_time_s{};
  double predicted_steady_state_error{};
  std::string source;
};

double result(const nlohmann::json& j, const char* key) {
  if (!j["results"].contains(key)) throw Error(fmt::format("ex05 summary: no result '{}'", key));
  return j["results"][key]["value"].get<double>();
}

Design load_design(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path))
    throw Error(fmt::format("{} not found: run ex05_pd_design first (same --out), or give --ex05-summary",
                            path.string()));
  const auto j = read_summary_json(path);
  Design d;
  d.source = path.string();
  d.gains.KP = static_cast<std::uint16_t>(result(j, "KP"));
  d.gains.KpDivPos = static_cast<std::uint8_t>(result(j, "KpDivPos"));
  d.gains.KD = static_cast<std::uint16_t>(result(j, "KD"));
  d.gains.KdDivPos = static_cast<std::uint8_t>(result(j, "KdDivPos"));
  d.h = result(j, "tick_period_s");
  d.plant = {result(j, "plant_K"), result(j, "plant_tau_s")};
  d.predicted_bandwidth_Hz = result(j, "predicted_bandwidth_hz");
  d.predicted_first_order_Hz = result(j, "predicted_first_order_bandwidth_hz");
  d.predicted_overshoot_pct = result(j, "predicted_overshoot_pct");
  d.predicted_rise_time_s = result(j, "predicted_rise_time_s");
  d.predicted_steady_state_error = result(j, "predicted_steady_state_error");
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  ExerciseCli cli("ex06_step_response", "Exercise 6: closed-loop step responses (handout 5.4.2.2)");
  std::string ex05_summary;
  std::vector<int> amplitudes;
  double load_g_m2 = 5.52;
  double record_s = 0.4;
  int gains_cli[4] = {-1, -1, -1, -1};
  auto& app = cli.app();
  app.add_option("--ex05-summary", ex05_summary, "ex05's summary.json (default <results>/ex05_pd_design/summary.json)");
  app.add_option("--amplitudes-counts", amplitudes, "step amplitudes [encoder counts; 1 count = 0.117 deg]");
  app.add_option("--load-g-m2", load_g_m2, "load inertia to pin on the output [g m^2]")->capture_default_str();
  app.add_option("--record-s", record_s, "recording per step [s]")->capture_default_str();
  app.add_option("--KP", gains_cli[0], "override ex05's KP");
  app.add_option("--KpDivPos", gains_cli[1], "override ex05's KpDivPos");
  app.add_option("--KD", gains_cli[2], "override ex05's KD");
  app.add_option("--KdDivPos", gains_cli[3], "override ex05's KdDivPos");

  return run_exercise(cli, argc, argv, [&](Exercise& ex) {
    const std::filesystem::path root = ex.options().out.empty() ? ResultFolder::default_root() : ex.options().out;
    Design d = load_design(ex05_summary.empty() ? root / "ex05_pd_design" / "summary.json"
                                                : std::filesystem::path(ex05_summary));
    if (gains_cli[0] >= 0) d.gains.KP = static_cast<std::uint16_t>(gains_cli[0]);
    if (gains_cli[1] >= 0) d.gains.KpDivPos = static_cast<std::uint8_t>(gains_cli[1]);
    if (gains_cli[2] >= 0) d.gains.KD = static_cast<std::uint16_t>(gains_cli[2]);
    if (gains_cli[3] >= 0) d.gains.KdDivPos = static_cast<std::uint8_t>(gains_cli[3]);
    if (amplitudes.empty())
      amplitudes = ex.quick() ? std::vector<int>{3, 30, 300} : std::vector<int>{3, 10, 30, 100, 300};
    for (int a : amplitudes)
      if (a <= 0 || a > 1400) throw RangeError(fmt::format("--amplitudes-counts: {} must be in 1..1400", a));
    const PdParameters pd = pd_from_gains(d.gains, d.h);
    const double kd_tick = pd.Kp * pd.Td_s / d.h;
    const double rad_per_count = ex.bus().map().at("position_setpoint").scale;
    fmt::print("gains from {}: KP {} KpDivPos {} KD {} KdDivPos {} (Kp {:.4g} PWM/count, Td {:.4g} ms)\n", d.source,
               d.gains.KP, d.gains.KpDivPos, d.gains.KD, d.gains.KdDivPos, pd.Kp, pd.Td_s * 1e3);

    auto& res = ex.open_results({{"amplitude", "counts"}, {"time", "s"}, {"tick_time", "s"}, {"setpoint", "counts"},
                                 {"position", "counts"}, {"pwm", "pwm"}, {"predicted_linear", "counts"},
                                 {"predicted_saturating", "counts"}},
                                {{"load_inertia_kg_m2", load_g_m2 * 1e-3}, {"KP", double(d.gains.KP)},
                                 {"KpDivPos", double(d.gains.KpDivPos)}, {"KD", double(d.gains.KD)},
                                 {"KdDivPos", double(d.gains.KdDivPos)}, {"record_s", record_s},
                                 {"gains_source", d.source}});
    const std::uint8_t a = ex.module();
    ModuleBus& bus = ex.bus();

    ex.step(fmt::format("pin the {:.2f} g m^2 load on module 0x{:02X}", load_g_m2, a));
    ex.bench_operator().attach_inertia(a, load_g_m2 * 1e-3);
    ex.step("program the PD and hold the present position");
    bus.set_raw(a, "mode", 0);
    bus.set_raw(a, "encoder_zero", 1);  // position 0 here; the setpoint follows
    program_pd_gains(bus, a, d.gains);
    bus.set_raw(a, "mode", 3);
    ex.wait(0.3);

    const RegisterInfo& setpoint_reg = bus.map().at("position_setpoint");
    std::vector<double> ov, rise, bw, bw_clock, sse, settle, sat, p_ov, p_rise, p_bw, p_sse, s_ov, s_rise, s_bw, s_sse;
    fmt::print("\n{:>8} {:>8} | {:>22} | {:>22} | {:>22} | {:>10} {:>6}\n", "step", "", "overshoot % meas/lin/sat",
               "rise ms meas/lin/sat", "bandwidth Hz meas/lin/sat", "ss err cnt", "sat %");
    std::size_t index = 0;
    for (int amplitude : amplitudes) {
      ex.progress(index++, amplitudes.size(), "steps");
      const int start = -amplitude / 2;
      const int target = start + amplitude;
      ex.step(fmt::format("step {} -> {} counts ({:.2f} deg)", start, target, amplitude * rad_per_count * 180.0 / std::numbers::pi));
      bus.set_raw(a, "position_setpoint", start);
      ex.wait(0.5);
      const double start_position = static_cast<double>(bus.get_raw(a, "encoder_position"));
      const double pwm_before = static_cast<double>(bus.get_raw(a, "applied_pwm"));
      const CycleWrite w{a, &setpoint_reg, target};
      const BusTrace trace = record_after_write(ex, std::span(&w, 1), record_s);
      const auto ticks = per_tick(trace);
      const double expected_kick = std::min(127.0, (pd.Kp + kd_tick) * amplitude);
      const std::int64_t t0 = first_reacting_tick(ticks, trace.samples.front().tick, pwm_before, +1, 0.5 * expected_kick);

      // Predictions on the firmware's time base (t = 0 at the reacting tick).
      PdSimulationOptions lin;
      lin.duration_s = record_s + 0.05;
      lin.substeps = 1;
      // From where the module actually rests (dry friction may leave it a count short).
      const double travel = target - start_position;
      const SimulatedStep linear = simulate_pd_step(d.plant, pd, travel, d.h, lin);
      PdSimulationOptions satur = lin;
      satur.clamp_pwm = true;
      const SimulatedStep saturating = simulate_firmware_step(d.plant, d.gains, travel, d.h, satur);
      auto predicted = [&](const SimulatedStep& s, std::int64_t k) {
        if (k < 0) return start_position;
        const auto i = static_cast<std::size_t>(std::min<std::int64_t>(k, static_cast<std::int64_t>(s.time_s.size()) - 1));
        return start_position + s.position_counts[i];
      };
      std::vector<double> tt, tc, y, yc;
      std::size_t saturated = 0, counted = 0;
      for (const auto& s : ticks) {
        const double t_tick = static_cast<double>(s.tick - t0) * d.h;  // firmware time base
        tt.push_back(t_tick);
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
        res.append({double(amplitude), tclk, static_cast<double>(s.tick - t0) * d.h, double(target), s.position_counts,
                    s.pwm, predicted(linear, s.tick - t0), predicted(saturating, s.tick - t0)});
      }
      StepMetricOptions o;
      o.absolute_band = 1.0;
      const StepMetrics m = step_metrics(tt, y, 0.0, start_position, target, o);
      const StepMetrics mc = step_metrics(tc, yc, 0.0, start_position, target, o);
      const StepMetrics ml = step_metrics(linear.time_s, linear.position_counts, 0.0, 0.0, travel, o);
      const StepMetrics ms = step_metrics(saturating.time_s, saturating.position_counts, 0.0, 0.0, travel, o);
      const double sat_fraction = counted ? double(saturated) / double(counted) : 0.0;
      fmt::print("{:>8} {:>8} | {:6.1f} {:6.1f} {:6.1f}   | {:6.1f} {:6.1f} {:6.1f}   | {:6.2f} {:6.2f} {:6.2f}   | {:>10.2f} {:>6.0f}\n",
                 amplitude, "counts", m.overshoot_pct, d.predicted_overshoot_pct, ms.overshoot_pct, m.rise_time_s * 1e3,
                 d.predicted_rise_time_s * 1e3, ms.rise_time_s * 1e3, m.bandwidth_Hz, d.predicted_first_order_Hz,
                 ms.bandwidth_Hz, m.steady_state_error, sat_fraction * 100.0);
      ov.push_back(m.overshoot_pct);
      rise.push_back(m.rise_time_s);
      bw.push_back(m.bandwidth_Hz);
      bw_clock.push_back(mc.bandwidth_Hz);
      sse.push_back(m.steady_state_error * rad_per_count);
      settle.push_back(m.settling_time_s);
      sat.push_back(sat_fraction);
      p_ov.push_back(d.predicted_overshoot_pct);
      p_rise.push_back(d.predicted_rise_time_s);
      p_bw.push_back(d.predicted_first_order_Hz);
      p_sse.push_back(d.predicted_steady_state_error * amplitude * rad_per_count);
      s_ov.push_back(ms.overshoot_pct);
      s_rise.push_back(ms.rise_time_s);
      s_bw.push_back(ms.bandwidth_Hz);
      s_sse.push_back(ms.steady_state_error * rad_per_count);
      (void)ml;  // the linear metrics are ex05's (amplitude-free)
    }
    ex.progress(amplitudes.size(), amplitudes.size(), "steps");
    fmt::print("(meas: this module; lin: ex05's linear prediction; sat: same plant with the integer PD and the PWM limit)\n");
    fmt::print("predicted -3 dB bandwidth of the sampled loop: {:.2f} Hz (first-order estimate of its step: {:.2f} Hz)\n",
               d.predicted_bandwidth_Hz, d.predicted_first_order_Hz);
    bus.set_raw(a, "mode", 0);

    std::vector<double> amp(amplitudes.begin(), amplitudes.end());
    res.set_result("amplitude_counts", amp, "counts");
    res.set_result("overshoot_pct", ov, "%");
    res.set_result("rise_time_s", rise, "s");
    res.set_result("bandwidth_hz", bw, "Hz");
    res.set_result("bandwidth_clock_hz", bw_clock, "Hz");
    res.set_result("settling_time_s", settle, "s");
    res.set_result("steady_state_error", sse, "rad");
    res.set_result("saturated_fraction", sat, "");
    res.set_result("predicted_overshoot_pct", p_ov, "%");
    res.set_result("predicted_rise_time_s", p_rise, "s");
    res.set_result("predicted_bandwidth_hz", p_bw, "Hz");
    res.set_result("predicted_bandwidth_3db_hz", d.predicted_bandwidth_Hz, "Hz");
    res.set_result("predicted_steady_state_error", p_sse, "rad");
    res.set_result("saturating_overshoot_pct", s_ov, "%");
    res.set_result("saturating_rise_time_s", s_rise, "s");
    res.set_result("saturating_bandwidth_hz", s_bw, "Hz");
    res.set_result("saturating_steady_state_error", s_sse, "rad");
    res.finish(RunStatus::complete);
  });
}

#include "dofbox/sim/simulated_step_check.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/module/firmware.hpp"
#include "dofbox/module/module_load.hpp"
#include "dofbox/sim/simulated_module.hpp"

namespace dofbox {

namespace {

SimulatedModuleOptions nominal_module() {
  SimulatedModuleOptions options;
  options.vary_parameters = false;
  return options;
}

// Position mode with `gains`, at rest at 0: where every check starts.
void program_position_loop(SimulatedModule& module, const PidGains& gains) {
  Firmware& fw = module.firmware();
  fw.write("KP", gains.KP);
  fw.write("KpDivPos", gains.KpDivPos);
  fw.write("KD", gains.KD);
  fw.write("KdDivPos", gains.KdDivPos);
  fw.write("KI", 0);
  fw.write("position_setpoint", 0);
  fw.write("mode", static_cast<std::int64_t>(ControlMode::position));
  module.run_ticks(20);
}

}  // namespace

FirmwareStepRun run_firmware_step(const ModuleParameters& nominal, double load_inertia_kg_m2, const PidGains& gains,
                                  int amplitude_counts, double duration_s) {
  if (amplitude_counts < -768 || amplitude_counts > 768)
    throw RangeError(fmt::format("step of {} counts: outside the +/-768 counts (+/-90 deg) range", amplitude_counts));
  SimulatedModule module(nominal, 1, ModuleLoad::inertia(load_inertia_kg_m2), nominal_module());
  program_position_loop(module, gains);
  Firmware& fw = module.firmware();
  fw.write("position_setpoint", amplitude_counts);
  FirmwareStepRun run;
  const double h = module.tick_period_s();
  const auto ticks = static_cast<long>(std::ceil(duration_s / h));
  long saturated = 0;
  for (long k = 0; k < ticks; ++k) {
    module.run_ticks(1);
    run.time_s.push_back(static_cast<double>(k) * h);
    run.position_counts.push_back(static_cast<double>(fw.read("encoder_position")));
    run.pwm.push_back(static_cast<double>(fw.read("applied_pwm")));
    if ((fw.read("status") & status_flag::pwm_saturated) != 0) ++saturated;
  }
  run.saturated_fraction = ticks > 0 ? static_cast<double>(saturated) / static_cast<double>(ticks) : 0.0;
  return run;
}


FirmwareSinePoint run_firmware_sine(const ModuleParameters& nominal, double load_inertia_kg_m2, const PidGains& gains,
                                    int amplitude_counts, double frequency_Hz, int settle_cycles, int measure_cycles) {
  if (amplitude_counts < 1 || amplitude_counts > 768) {
    throw RangeError(fmt::format("sine of {} counts: outside 1 .. 768 counts (+/-90 deg)", amplitude_counts));
  }
  SimulatedModule module(nominal, 1, ModuleLoad::inertia(load_inertia_kg_m2), nominal_module());
  program_position_loop(module, gains);
  Firmware& fw = module.firmware();
  const double h = module.tick_period_s();
  if (!(frequency_Hz > 0.0) || frequency_Hz >= 0.5 / h) {
    throw RangeError(fmt::format("sine at {} Hz: outside 0 .. {} Hz (Nyquist of the firmware loop)", frequency_Hz,
                                 0.5 / h));
  }
  const double w = 2.0 * std::numbers::pi * frequency_Hz;
  const auto ticks_per_cycle = 1.0 / (frequency_Hz * h);
  const auto settle = static_cast<long>(std::ceil(settle_cycles * ticks_per_cycle));
  const auto measure = static_cast<long>(std::round(measure_cycles * ticks_per_cycle));
  double in_phase = 0.0, quadrature = 0.0;
  long saturated = 0;
  for (long k = 0; k < settle + measure; ++k) {
    const double t = static_cast<double>(k) * h;
    fw.write("position_setpoint", static_cast<std::int64_t>(std::lround(amplitude_counts * std::sin(w * t))));
    module.run_ticks(1);
    if (k < settle) continue;
    const double y = static_cast<double>(fw.read("encoder_position"));
    in_phase += y * std::sin(w * t);
    quadrature += y * std::cos(w * t);
    if ((fw.read("status") & status_flag::pwm_saturated) != 0) ++saturated;
  }
  FirmwareSinePoint p;
  p.frequency_Hz = frequency_Hz;
  const double n = static_cast<double>(measure);
  p.gain = 2.0 * std::hypot(in_phase, quadrature) / n / amplitude_counts;
  p.phase_deg = std::atan2(quadrature, in_phase) * 180.0 / std::numbers::pi;
  p.saturated_fraction = static_cast<double>(saturated) / n;
  return p;
}

FirmwareSweep sweep_firmware_bandwidth(const ModuleParameters& nominal, double load_inertia_kg_m2,
                                       const PidGains& gains, int amplitude_counts, double from_Hz, double to_Hz,
                                       double step_factor) {
  FirmwareSweep sweep;
  sweep.amplitude_counts = amplitude_counts;
  const double half_power = 1.0 / std::sqrt(2.0);
  for (double f = from_Hz; f <= to_Hz * (1.0 + 1e-9); f *= step_factor) {
    const FirmwareSinePoint p = run_firmware_sine(nominal, load_inertia_kg_m2, gains, amplitude_counts, f);
    sweep.peak_gain = std::max(sweep.peak_gain, p.gain);
    sweep.max_saturated_fraction = std::max(sweep.max_saturated_fraction, p.saturated_fraction);
    sweep.points.push_back(p);
    if (p.gain < half_power) {
      if (sweep.points.size() == 1) {
        sweep.bandwidth_Hz = f;  // below half power from the first point on: at most this
      } else {
        const FirmwareSinePoint& a = sweep.points[sweep.points.size() - 2];
        const double x = (a.gain - half_power) / (a.gain - p.gain);
        sweep.bandwidth_Hz = std::exp(std::log(a.frequency_Hz) + x * (std::log(f) - std::log(a.frequency_Hz)));
      }
      break;
    }
  }
  return sweep;
}

}  // namespace dofbox

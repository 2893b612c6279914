#pragma once
// Runs the bit-exact firmware on the full simulated plant (friction, backlash, PWM
// limits; SimulatedModule with vary_parameters = false, i.e. the nominal module)
// for one position step, with no bus in between: how exercise 5 checks its gains
// before exercise 6 measures them.
#include <cstdint>
#include <vector>

#include "dofbox/module/fixed_point_pid.hpp"
#include "dofbox/module/module_parameters.hpp"

namespace dofbox {

struct FirmwareStepRun {
  std::vector<double> time_s;            ///< tick k h; t = 0 is the tick that first sees the setpoint
  std::vector<double> position_counts;   ///< encoder_position sampled at each tick
  std::vector<double> pwm;               ///< applied_pwm of that tick
  double saturated_fraction{};           ///< share of ticks with the PWM clamped (status 0x02)
};

/// Position mode with `gains`, at rest at 0, then a step of `amplitude_counts` for
/// `duration_s`. Throws RangeError for an amplitude outside +/-768 counts.
FirmwareStepRun run_firmware_step(const ModuleParameters& nominal, double load_inertia_kg_m2,
                                  const PidGains& gains, int amplitude_counts, double duration_s);

/// The closed loop's response to one sine setpoint (firmware + nominal module).
struct FirmwareSinePoint {
  double frequency_Hz{};
  double gain{};                  ///< |position| / |setpoint| of the fundamental
  double phase_deg{};             ///< of the position against the setpoint (lag negative)
  double saturated_fraction{};    ///< share of measured ticks with the PWM clamped
};

/// A small-amplitude sine sweep: the -3 dB bandwidth as the spec defines it (the
/// frequency where the closed loop's gain first falls below 1/sqrt(2)), measured on
/// the bit-exact firmware instead of read off a step.
struct FirmwareSweep {
  int amplitude_counts{};
  std::vector<FirmwareSinePoint> points;  ///< rising frequency
  double bandwidth_Hz{};          ///< interpolated (log frequency) at gain 1/sqrt(2); 0: not reached
  double peak_gain{};             ///< the largest gain of the sweep (resonance)
  double max_saturated_fraction{};
};

/// Position mode with `gains`, a setpoint round(amplitude sin(2 pi f t)) written every
/// tick; after `settle_cycles`, the fundamental of encoder_position over
/// `measure_cycles` whole periods. Throws RangeError for an amplitude outside 1..768
/// counts or a frequency outside (0, Nyquist).
FirmwareSinePoint run_firmware_sine(const ModuleParameters& nominal, double load_inertia_kg_m2, const PidGains& gains,
                                    int amplitude_counts, double frequency_Hz, int settle_cycles = 3,
                                    int measure_cycles = 4);

/// Sweeps from `from_Hz` by factors of `step_factor` until the gain has fallen below
/// 1/sqrt(2) (or `to_Hz`).
FirmwareSweep sweep_firmware_bandwidth(const ModuleParameters& nominal, double load_inertia_kg_m2,
                                       const PidGains& gains, int amplitude_counts, double from_Hz = 2.0,
                                       double to_Hz = 100.0, double step_factor = 1.06);

}  // namespace dofbox

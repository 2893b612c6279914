#pragma once
// Exercise 1's measurements on the bench (handout 5.3.1.1.1), real or simulated:
//  * break-away: with the bar unloaded, the PWM is raised one step at a time until
//    the encoder moves by one count; static friction lies between the stall torques
//    k_M i of the last PWM that held and the first that moved (the midpoint is
//    reported: the resolution is one PWM step, 0.117 mN m at 9 V);
//  * slow sweeps: for each load the bar goes to -range in position mode, then speed
//    mode drives it up to +range and back down at a near-motionless speed while the
//    encoder and the motor current are sampled.
#include <cstdint>
#include <functional>
#include <vector>

#include "dofbox/analysis/efficiency_analysis.hpp"
#include "dofbox/lab/protocol_context.hpp"
#include "dofbox/module/fixed_point_pid.hpp"

namespace dofbox {

struct SweepOptions {
  double range_rad{1.047};           // +/- 60 deg
  double speed_rad_s{0.15};          // at the output: "near motionless"
  double sample_period_s{0.02};
  double settle_after_reversal_s{0.6};  // backlash crossing and friction reversal
};

struct BreakAway {
  int direction{};                   // +1 / -1
  int pwm{};                         // the last PWM that did not move the motor
  double current_A{};                // stall current midway to the next PWM step
  double torque_Nm{};                // k_M current, at the motor
};

/// Position-loop gains for the sweeps, P only: at a near-motionless speed the encoder
/// changes by one count every few ticks, and each change would give a derivative kick
/// of KD PWM: with KD = 24 that is a 0.2 A spike in the very current the exercise
/// measures. Kp = 4 PWM/count tracks slowly against 0.5 N m.
inline constexpr PidGains kTrackingGains{4, 0, 0, 0, 0, 0};

/// Mode off, kTrackingGains, the full PWM range and the bench watchdog
/// (kBenchWatchdogTimeout_s: stops the motor if the program dies) on module `address`.
void configure_tracking_gains(const ProtocolContext& context, std::uint8_t address);

/// One break-away measurement (the module must be unloaded). Throws Error if the
/// motor has not moved at PWM 127.
BreakAway measure_break_away(const ProtocolContext& context, std::uint8_t address, int direction,
                             double torque_constant_Nm_per_A);

/// Sweeps up then down at one load; `on_sample` sees every sample as it is taken.
void sweep_load(const ProtocolContext& context, std::uint8_t address, double load_amplitude_Nm,
                const SweepOptions& options,
                const std::function<void(double time_s, const EfficiencySample&)>& on_sample);

}  // namespace dofbox

#include "dofbox/protocols/efficiency_experiment.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/bus/module_commands.hpp"

namespace dofbox {

void configure_tracking_gains(const ProtocolContext& context, std::uint8_t m) {
  ModuleBus& bus = context.bus;
  set_mode(bus, m, ControlMode::off);
  program_gains(bus, m, kTrackingGains);
  bus.set_raw(m, "pwm_limit", kFullPwmLimit);
  arm_watchdog(bus, m, kBenchWatchdogTimeout_s);  // stops the motor if this program dies
}

BreakAway measure_break_away(const ProtocolContext& context, std::uint8_t m, int direction,
                             double torque_constant_Nm_per_A) {
  ModuleBus& bus = context.bus;
  const RegisterMap& map = bus.map();
  const CycleRead reads[] = {{m, &map.at("encoder_position")}, {m, &map.at("motor_current")}};
  bus.set_raw(m, "pwm_setpoint", 0);
  set_mode(bus, m, ControlMode::pwm);
  context.wait(0.2);
  const std::int64_t start = bus.cycle({}, reads)[0];
  BreakAway b;
  b.direction = direction;
  double held_current_A = 0.0;
  for (int pwm = 1; pwm <= 127; ++pwm) {
    const CycleWrite write[] = {{m, &map.at("pwm_setpoint"), direction * pwm}};
    bus.cycle(write, {});
    context.wait(0.05);  // > 10 mechanical time constants of the unloaded motor
    // Several readings per step: the current sense is noisy (a few mA), and a motor
    // that just broke away turns slowly enough to need a while for its first count.
    double sum_A = 0.0;
    bool moved = false;
    constexpr int readings = 6;
    for (int k = 0; k < readings; ++k) {
      context.wait(0.02);
      const auto values = bus.cycle({}, reads);
      moved = moved || values[0] != start;
      sum_A += map.at("motor_current").to_si(values[1]);
    }
    if (moved) {
      // The first count of motion: static friction lies between the stall torques of
      // this PWM and the one before. The stall current is proportional to the PWM, so
      // the midpoint is the held current scaled by (pwm - 1/2) / (pwm - 1).
      bus.set_raw(m, "pwm_setpoint", 0);
      set_mode(bus, m, ControlMode::off);
      b.pwm = pwm - 1;
      b.current_A = pwm > 1 ? held_current_A * (pwm - 0.5) / (pwm - 1.0) : 0.0;
      b.torque_Nm = torque_constant_Nm_per_A * std::abs(b.current_A);
      return b;
    }
    held_current_A = sum_A / readings;  // stall current U / R, averaged
  }
  set_mode(bus, m, ControlMode::off);
  throw Error(fmt::format("module 0x{:02X}: the motor did not move at PWM {}: is it blocked?", m, 127 * direction));
}

void sweep_load(const ProtocolContext& context, std::uint8_t m, double load_amplitude_Nm, const SweepOptions& options,
                const std::function<void(double, const EfficiencySample&)>& on_sample) {
  ModuleBus& bus = context.bus;
  const RegisterMap& map = bus.map();
  const RegisterInfo& position = map.at("encoder_position");
  const RegisterInfo& current = map.at("motor_current");
  const CycleRead reads[] = {{m, &position}, {m, &current}};

  // Start at the bottom of the range, in position mode.
  bus.set(m, "position_setpoint", -options.range_rad);
  set_mode(bus, m, ControlMode::position);
  context.wait(1.5);

  const double speed_lsb = map.at("speed_setpoint").scale;
  for (int direction : {+1, -1}) {
    bus.set_raw(m, "speed_setpoint", std::lround(direction * options.speed_rad_s / speed_lsb));
    set_mode(bus, m, ControlMode::speed);
    const double t_start = context.clock.now_s();
    for (;;) {
      context.wait(options.sample_period_s);
      const auto values = bus.cycle({}, reads);
      const double angle = position.to_si(values[0]);
      const double t = context.clock.now_s();
      if (t - t_start >= options.settle_after_reversal_s) {
        on_sample(t, EfficiencySample{load_amplitude_Nm, angle, current.to_si(values[1]), direction});
      }
      if (direction > 0 ? angle >= options.range_rad : angle <= -options.range_rad) break;
      if (t - t_start > 4.0 * options.range_rad / options.speed_rad_s + 5.0) {
        throw Error(fmt::format("module 0x{:02X}: the sweep did not reach {:+.0f} deg in time (stuck at {:.1f} deg)",
                                m, direction * options.range_rad * 180 / std::numbers::pi, angle * 180 / std::numbers::pi));
      }
    }
  }
  // Hold where the sweep ended.
  bus.set(m, "position_setpoint", -options.range_rad);
  set_mode(bus, m, ControlMode::position);
}

}  // namespace dofbox

#include "dofbox/bus/module_commands.hpp"

namespace dofbox {

void arm_watchdog(ModuleBus& bus, std::uint8_t address, double timeout_s) {
  bus.set(address, "watchdog_timeout", timeout_s);
}

void set_mode(ModuleBus& bus, std::uint8_t address, ControlMode mode) {
  bus.set_raw(address, "mode", static_cast<std::int64_t>(mode));
}

void program_gains(ModuleBus& bus, std::uint8_t address, const PidGains& gains) {
  bus.set_raw(address, "KP", gains.KP);
  bus.set_raw(address, "KpDivPos", gains.KpDivPos);
  bus.set_raw(address, "KD", gains.KD);
  bus.set_raw(address, "KdDivPos", gains.KdDivPos);
  bus.set_raw(address, "KI", gains.KI);
  bus.set_raw(address, "KiDivPos", gains.KiDivPos);
}

double enter_position_mode(ModuleBus& bus, std::uint8_t address, const PidGains& gains, std::int64_t pwm_limit,
                           std::optional<double> setpoint_rad) {
  // Off first: new gains must not act on an old setpoint for a tick.
  set_mode(bus, address, ControlMode::off);
  program_gains(bus, address, gains);
  bus.set_raw(address, "pwm_limit", pwm_limit);
  if (setpoint_rad) {
    bus.set(address, "position_setpoint", *setpoint_rad);
  } else {
    bus.set_raw(address, "position_setpoint", bus.get_raw(address, "encoder_position"));
  }
  set_mode(bus, address, ControlMode::position);
  return bus.get(address, "encoder_position");
}

void enter_position_mode_all(ModuleBus& bus, std::span<const std::uint8_t> addresses, const PidGains& gains,
                             std::int64_t pwm_limit, std::optional<double> setpoint_rad) {
  for (std::uint8_t a : addresses) enter_position_mode(bus, a, gains, pwm_limit, setpoint_rad);
}

}  // namespace dofbox

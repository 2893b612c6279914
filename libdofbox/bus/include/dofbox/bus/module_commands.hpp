#pragma once
// "Program the module": the few register sequences every program sends to a module
// (set its mode, write its gains, take it into position control where it stands or at
// a given angle, stop it). Written once here and used by the exercises, the robot,
// the bench tool and the tests, so no program spells a mode number or a gains
// register by hand.
#include <cstdint>
#include <optional>
#include <span>

#include "dofbox/bus/module_bus.hpp"
#include "dofbox/module/fixed_point_pid.hpp"
#include "dofbox/module/register_map.hpp"

namespace dofbox {

/// Stiff gains for holding a module "blocked at its setpoint" (handout exercise 2):
/// Kp = 12 PWM/count (one count of error already overcomes the motor's stiction),
/// Td = 5 ms (KD = Kp Td / h = 16), no integral.
inline constexpr PidGains kStiffPositionGains{12, 0, 16, 0, 0, 0};

/// The robot's joint gains: Kp = 24 * 2^-2 = 6 PWM/count, KD * 2^-KdDivPos = 24 PWM/count
/// per tick (Td = 4 h = 15 ms), no integral.
inline constexpr PidGains kRobotJointGains{24, 2, 96, 2, 0, 0};

/// pwm_limit's full range (data/registers.toml: max = reset = 128).
inline constexpr std::int64_t kFullPwmLimit = 128;

/// The watchdog a program at a bench arms on every module it drives: a motor goes off
/// (mode 0) this long after the last bus transaction reached its module, so a program
/// that dies (kill -9, a crash, a closed terminal) leaves no motor running. Long enough
/// for the slowest transaction with its retries, short enough that a held joint does not
/// go on pushing for long.
inline constexpr double kBenchWatchdogTimeout_s = 0.5;

/// Writes `watchdog_timeout` [s] (0 disables the watchdog).
void arm_watchdog(ModuleBus& bus, std::uint8_t address, double timeout_s);

/// Writes the `mode` register.
void set_mode(ModuleBus& bus, std::uint8_t address, ControlMode mode);

/// Writes KP, KpDivPos, KD, KdDivPos, KI, KiDivPos (the integral limit is the
/// firmware's own). Out-of-range gains are refused by the register map (RangeError).
void program_gains(ModuleBus& bus, std::uint8_t address, const PidGains& gains);

/// Takes the module into position control: mode off, gains, `pwm_limit`, the setpoint
/// (where the output stands now when `setpoint_rad` is empty, so nothing jumps), then
/// mode position. Returns the output angle the module holds [rad].
double enter_position_mode(ModuleBus& bus, std::uint8_t address, const PidGains& gains,
                           std::int64_t pwm_limit = kFullPwmLimit,
                           std::optional<double> setpoint_rad = std::nullopt);

/// enter_position_mode() for every address (the robot's joints).
void enter_position_mode_all(ModuleBus& bus, std::span<const std::uint8_t> addresses, const PidGains& gains,
                             std::int64_t pwm_limit, std::optional<double> setpoint_rad = std::nullopt);

}  // namespace dofbox

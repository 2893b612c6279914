#include "dofbox/sim/simulated_module.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace dofbox;

namespace {

const ModuleParameters& nominal() {
  static const ModuleParameters p = nominal_module_parameters();
  return p;
}

SimulatedModuleOptions exact() {
  SimulatedModuleOptions o;
  o.vary_parameters = false;
  return o;
}

// A PD the loop is known to settle with on the 5.52 g m^2 load (handout 5.4.2).
void configure_pd(SimulatedModule& m) {
  m.firmware().write("KP", 3);
  m.firmware().write("KpDivPos", 0);
  m.firmware().write("KD", 24);
  m.firmware().write("KdDivPos", 0);
}

}  // namespace

TEST(SimulatedModule, PositionLoopSettlesOnTheSetpoint) {
  SimulatedModule m(nominal(), 1, ModuleLoad::inertia(5.52e-3), exact());
  configure_pd(m);
  m.firmware().write("mode", static_cast<int>(ControlMode::position));
  m.firmware().write("position_setpoint", 200);
  m.advance_to(1.5);
  const double target_rad = 200 * nominal().encoder_rad_per_count();
  // The encoder (motor side) is within a few counts of the setpoint: dry friction
  // leaves a small dead band of |e| Kp < the PWM that breaks friction away.
  EXPECT_NEAR(static_cast<double>(m.firmware().read("encoder_position")), 200.0, 3.0);
  EXPECT_NEAR(m.plant().motor_angle_rad() / nominal().reducer.ratio, target_rad, 4e-3);
  // The output is there too, within the backlash.
  EXPECT_NEAR(m.plant().output_angle_rad(), target_rad, nominal().reducer.backlash_rad);
  EXPECT_LT(std::abs(m.plant().output_velocity_rad_s()), 0.05);
}

TEST(SimulatedModule, AdvanceRunsTheTicksDueAt264Hz) {
  SimulatedModule m(nominal(), 1, {}, exact());
  m.advance_to(1.0);
  EXPECT_EQ(m.firmware().read("tick_counter"), 264);
  m.advance_to(0.5);  // the past: nothing happens
  EXPECT_EQ(m.firmware().read("tick_counter"), 264);
  EXPECT_NEAR(m.time_s(), 1.0, 1e-12);
}

TEST(SimulatedModule, PwmModeReachesTheNoLoadSpeedOfTheBridgeVoltage) {
  SimulatedModule m(nominal(), 1, {}, exact());
  m.firmware().write("mode", static_cast<int>(ControlMode::pwm));
  m.firmware().write("pwm_setpoint", 64);  // half of the 9 V bridge = 4.5 V
  m.advance_to(0.3);
  const double u = 4.5;
  const auto& p = nominal();
  // Friction lowers the no-load speed below U/kM; the current balances friction.
  const double omega_max = u / p.motor.torque_constant_Nm_per_A;
  const double omega = m.plant().motor_velocity_rad_s();
  EXPECT_LT(omega, omega_max);
  EXPECT_GT(omega, 0.9 * omega_max);
  const double current = static_cast<double>(m.firmware().read("motor_current")) * p.current_sense.resolution_A;
  EXPECT_NEAR(current, (u - p.motor.torque_constant_Nm_per_A * omega) / p.motor.resistance_ohm, 0.01);
}

TEST(SimulatedModule, SameSeedSameRunDifferentSeedsDifferentModules) {
  auto run = [](std::uint64_t seed) {
    SimulatedModule m(nominal(), seed, ModuleLoad::inertia(5.52e-3));
    configure_pd(m);
    m.firmware().write("mode", static_cast<int>(ControlMode::position));
    m.firmware().write("position_setpoint", 300);
    std::vector<std::int64_t> trace;
    for (int k = 1; k <= 100; ++k) {
      m.advance_to(k * 0.005);
      trace.push_back(m.firmware().read("potentiometer"));
      trace.push_back(m.firmware().read("motor_current"));
    }
    return std::make_pair(trace, m.parameters().reducer.backlash_rad);
  };
  const auto a = run(7);
  const auto b = run(7);
  const auto c = run(8);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
  EXPECT_NE(a.second, c.second);
}

TEST(SimulatedModule, WatchdogStopsTheMotorWhenTheBusGoesSilent) {
  SimulatedModule m(nominal(), 1, {}, exact());
  m.firmware().write("watchdog_timeout", 50);
  m.firmware().write("mode", static_cast<int>(ControlMode::pwm));
  m.firmware().write("pwm_setpoint", 100);
  m.advance_to(0.04);
  EXPECT_GT(m.plant().motor_velocity_rad_s(), 50.0);
  m.advance_to(1.0);
  EXPECT_EQ(m.firmware().mode(), ControlMode::off);
  EXPECT_NEAR(m.plant().motor_velocity_rad_s(), 0.0, 1e-6);
}

TEST(SimulatedModule, PowerCycleResetsRegistersButNotMechanics) {
  SimulatedModule m(nominal(), 1, {}, exact());
  m.firmware().write("mode", static_cast<int>(ControlMode::pwm));
  m.firmware().write("pwm_setpoint", 60);
  m.advance_to(0.2);
  const double angle = m.plant().motor_angle_rad();
  m.power_cycle();
  EXPECT_EQ(m.firmware().mode(), ControlMode::off);
  EXPECT_NE(m.firmware().read("status") & status_flag::reset_occurred, 0);
  EXPECT_DOUBLE_EQ(m.plant().motor_angle_rad(), angle);
  m.advance_to(0.21);
  // The encoder counter restarts at power-up: the position reads near 0 again.
  EXPECT_LT(std::abs(m.firmware().read("encoder_position")), 40);
}

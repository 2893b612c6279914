#include "dofbox/module/firmware.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"

using namespace dofbox;

namespace {

SensorSample at(std::int32_t encoder) { return SensorSample{encoder, 0, 0}; }

}  // namespace

TEST(Firmware, PowersUpOffWithResetValues) {
  Firmware fw;
  EXPECT_EQ(fw.mode(), ControlMode::off);
  EXPECT_EQ(fw.read("device_id"), 0xDB);
  EXPECT_EQ(fw.read("status"), status_flag::reset_occurred);
  EXPECT_EQ(fw.read("position_max"), 768);
  EXPECT_EQ(fw.tick(at(100)), 0);
}

TEST(Firmware, I2cWriteAndReadAreBigEndianThroughTheMap) {
  Firmware fw;
  const auto& sp = fw.map().at("position_setpoint");
  const std::uint8_t bytes[] = {0xFF, 0x38};  // -200
  ASSERT_TRUE(fw.i2c_write(sp.address, bytes));
  EXPECT_EQ(fw.read("position_setpoint"), -200);
  std::uint8_t out[2] = {};
  ASSERT_TRUE(fw.i2c_read(sp.address, out));
  EXPECT_EQ(out[0], 0xFF);
  EXPECT_EQ(out[1], 0x38);
}

TEST(Firmware, MultiRegisterReadAutoIncrements) {
  Firmware fw;
  fw.write("KP", 0x1234);
  fw.write("KpDivPos", 5);
  fw.write("KdDivPos", 6);
  std::uint8_t out[4] = {};
  ASSERT_TRUE(fw.i2c_read(fw.map().at("KP").address, out));
  EXPECT_EQ(out[0], 0x12);
  EXPECT_EQ(out[1], 0x34);
  EXPECT_EQ(out[2], 5);
  EXPECT_EQ(out[3], 6);
}

TEST(Firmware, RejectsReadOnlyPartialAndOutOfRangeWritesAtomically) {
  Firmware fw;
  fw.write("status", 0xFFFF);  // clear
  const std::uint8_t ro[] = {0, 1};
  EXPECT_FALSE(fw.i2c_write(fw.map().at("encoder_position").address, ro));
  EXPECT_EQ(fw.read("status") & status_flag::rejected_write, status_flag::rejected_write);

  const std::uint8_t half[] = {0x01};
  EXPECT_FALSE(fw.i2c_write(fw.map().at("position_setpoint").address, half));
  // KP (2 bytes) then KpDivPos = 16 (out of range): nothing is applied.
  const std::uint8_t gains[] = {0x00, 0x07, 16};
  EXPECT_FALSE(fw.i2c_write(fw.map().at("KP").address, gains));
  EXPECT_EQ(fw.read("KP"), 1);
  const std::uint8_t beyond_90deg[] = {0x03, 0x01};  // 769 counts
  EXPECT_FALSE(fw.i2c_write(fw.map().at("position_setpoint").address, beyond_90deg));
  EXPECT_THROW(fw.write("KP", 40000), RangeError);
}

TEST(Firmware, StatusIsWriteOneToClear) {
  Firmware fw;
  fw.write("status", status_flag::reset_occurred);
  EXPECT_EQ(fw.read("status"), 0);
}

TEST(Firmware, PositionModeRunsThePidAndClampsToPwmLimit) {
  Firmware fw;
  fw.write("KP", 3);
  fw.write("KpDivPos", 1);
  fw.write("KD", 0);
  fw.write("mode", static_cast<int>(ControlMode::position));
  fw.write("position_setpoint", 10);
  EXPECT_EQ(fw.tick(at(0)), 15);  // (3*10) >> 1
  fw.write("position_setpoint", 768);
  EXPECT_EQ(fw.tick(at(0)), 127);
  EXPECT_NE(fw.read("status") & status_flag::pwm_saturated, 0);
  fw.write("pwm_limit", 50);
  EXPECT_EQ(fw.tick(at(0)), 50);
  fw.write("position_setpoint", -768);
  EXPECT_EQ(fw.tick(at(0)), -50);
  EXPECT_EQ(fw.read("applied_pwm"), -50);
}

TEST(Firmware, PositionMinMaxClampTheSetpoint) {
  Firmware fw;
  fw.write("KP", 1);
  fw.write("KD", 0);
  fw.write("position_max", 20);
  fw.write("mode", static_cast<int>(ControlMode::position));
  fw.write("position_setpoint", 100);
  EXPECT_EQ(fw.tick(at(0)), 20);
  EXPECT_NE(fw.read("status") & status_flag::setpoint_clamped, 0);
}

TEST(Firmware, PwmModeAppliesSetpointWithinLimit) {
  Firmware fw;
  fw.write("mode", static_cast<int>(ControlMode::pwm));
  fw.write("pwm_setpoint", -128);
  EXPECT_EQ(fw.tick(at(0)), -128);
  fw.write("pwm_limit", 100);
  EXPECT_EQ(fw.tick(at(0)), -100);
}

TEST(Firmware, SpeedModeMovesTheSetpointBySpeedOver256PerTick) {
  Firmware fw;
  fw.write("KP", 1);
  fw.write("KD", 0);
  fw.write("mode", static_cast<int>(ControlMode::speed));
  fw.write("speed_setpoint", 512);  // 2 counts per tick
  std::int16_t pwm = 0;
  for (int i = 0; i < 10; ++i) pwm = fw.tick(at(0));
  EXPECT_EQ(pwm, 20);  // setpoint 20 counts ahead of a motionless module
}

TEST(Firmware, EncoderZeroingMakesThePresentPositionZero) {
  Firmware fw;
  fw.tick(at(500));
  EXPECT_EQ(fw.read("encoder_position"), 500);
  fw.write("encoder_zero", 1);
  fw.tick(at(510));
  EXPECT_EQ(fw.read("encoder_position"), 10);
  fw.tick(at(-20));
  EXPECT_EQ(fw.read("encoder_position"), -520);
}

TEST(Firmware, SpeedRegisterCountsOverEightTicks) {
  Firmware fw;
  for (int k = 1; k <= 20; ++k) fw.tick(at(3 * k));
  EXPECT_EQ(fw.read("speed"), 24);
}

TEST(Firmware, WatchdogTurnsTheMotorOffWhenThePcIsSilent) {
  Firmware fw;
  fw.write("watchdog_timeout", 100);  // 26.4 ticks -> trips at tick 27
  fw.write("mode", static_cast<int>(ControlMode::pwm));
  fw.write("pwm_setpoint", 80);
  for (int k = 0; k < 26; ++k) ASSERT_EQ(fw.tick(at(0)), 80) << k;
  EXPECT_EQ(fw.tick(at(0)), 0);
  EXPECT_EQ(fw.mode(), ControlMode::off);
  EXPECT_NE(fw.read("status") & status_flag::watchdog_tripped, 0);
  // Re-arming the mode clears the flag; bus traffic keeps it from tripping.
  fw.write("mode", static_cast<int>(ControlMode::pwm));
  for (int k = 0; k < 100; ++k) {
    std::uint8_t out[2];
    fw.i2c_read(fw.map().at("encoder_position").address, out);
    ASSERT_EQ(fw.tick(at(0)), 80);
  }
}

TEST(Firmware, TickCounterWraps) {
  Firmware fw;
  for (int k = 0; k < 65537; ++k) fw.tick(at(0));
  EXPECT_EQ(fw.read("tick_counter"), 1);
}

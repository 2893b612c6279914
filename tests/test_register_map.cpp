#include "dofbox/module/register_map.hpp"

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/data_file.hpp"
#include "dofbox/base/errors.hpp"
#include "dofbox/module/module_parameters.hpp"

using dofbox::RegisterMap;
using ::testing::HasSubstr;

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string error_for(const std::string& text) {
  // One file per test: ctest runs tests in parallel processes.
  const auto path = std::filesystem::temp_directory_path() /
                    (std::string("dofbox_registers_test_") +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".toml");
  {
    std::ofstream out(path);
    out << text;
  }
  try {
    RegisterMap::load(path);
  } catch (const dofbox::DataError& e) {
    return e.what();
  }
  return "no error";
}

const char* one_register = R"(
[[register]]
name = "mode"
address = 0x04
width_bits = 8
signed = false
access = "rw"
scale = 1.0
unit = ""
min = 0
max = 3
reset = 0
description = "x"
)";

}  // namespace

TEST(RegisterMap, ShippedMapHasTheHandoutsGainRegisters) {
  const RegisterMap& map = RegisterMap::shipped();
  for (const char* name : {"KP", "KpDivPos", "KD", "KdDivPos", "position_setpoint",
                           "encoder_position", "potentiometer", "motor_current", "applied_pwm",
                           "watchdog_timeout", "encoder_zero", "status", "mode", "device_id"}) {
    EXPECT_NE(map.find(name), nullptr) << name;
  }
  EXPECT_EQ(map.at("pwm_setpoint").min, -128);  // handout 5.4.1.1
  EXPECT_EQ(map.at("pwm_setpoint").max, 127);
}

TEST(RegisterMap, PositionScaleAgreesWithModuleParameters) {
  const auto p = dofbox::nominal_module_parameters();
  const RegisterMap& map = RegisterMap::shipped();
  EXPECT_NEAR(map.at("encoder_position").scale, p.encoder_rad_per_count(), 1e-15);
  EXPECT_NEAR(map.at("position_setpoint").scale, p.encoder_rad_per_count(), 1e-15);
  // +/-90 deg is +/-768 counts.
  EXPECT_NEAR(map.at("position_max").to_si(map.at("position_max").max), std::numbers::pi / 2, 1e-12);
  const double pot_lsb = p.potentiometer.electrical_travel_rad /
                         static_cast<double>(1 << p.potentiometer.adc_bits);
  EXPECT_NEAR(map.at("potentiometer").scale, pot_lsb, 1e-12);
  EXPECT_NEAR(map.at("motor_current").scale, p.current_sense.resolution_A, 1e-15);
  EXPECT_NEAR(map.at("tick_counter").scale, p.tick_period_s(), 1e-15);
}

TEST(RegisterMap, EncodesBigEndianAndSignExtends) {
  const auto& r = RegisterMap::shipped().at("position_setpoint");
  EXPECT_EQ(r.encode(-2), (std::vector<std::uint8_t>{0xFF, 0xFE}));
  EXPECT_EQ(r.encode(300), (std::vector<std::uint8_t>{0x01, 0x2C}));
  const std::uint8_t bytes[] = {0xFF, 0xFE};
  EXPECT_EQ(r.decode(bytes), -2);
  const auto& u = RegisterMap::shipped().at("status");
  EXPECT_EQ(u.decode(bytes), 0xFFFE);
}

TEST(RegisterMap, FromSiRejectsSetpointBeyondNinetyDegrees) {
  const auto& r = RegisterMap::shipped().at("position_setpoint");
  EXPECT_EQ(r.from_si(std::numbers::pi / 4), 384);
  try {
    r.from_si(std::numbers::pi * 100 / 180);
    FAIL() << "100 deg accepted";
  } catch (const dofbox::RangeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("position_setpoint"));
    EXPECT_THAT(e.what(), HasSubstr("1.74533"));  // the value
    EXPECT_THAT(e.what(), HasSubstr("1.5708"));   // the limit
  }
}

TEST(RegisterMap, GainBeyondSixteenBitsIsRejected) {
  const auto& kp = RegisterMap::shipped().at("KP");
  EXPECT_NO_THROW(kp.check_raw(32767));
  EXPECT_THROW(kp.check_raw(40000), dofbox::RangeError);
  EXPECT_THROW(kp.check_raw(-1), dofbox::RangeError);
}

TEST(RegisterMap, UnknownRegisterListsTheKnownOnes) {
  try {
    RegisterMap::shipped().at("kp");
    FAIL();
  } catch (const dofbox::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown register 'kp'"));
    EXPECT_THAT(e.what(), HasSubstr("KP"));
  }
}

TEST(RegisterMap, LoaderRejectsOverlapDuplicatesAndBadLimits) {
  EXPECT_EQ(error_for(one_register), "no error");
  std::string overlap = std::string(one_register) + one_register;
  overlap.replace(overlap.rfind("\"mode\""), 6, "\"mode2\"");
  EXPECT_THAT(error_for(overlap), HasSubstr("overlaps mode"));
  EXPECT_THAT(error_for(std::string(one_register) + one_register), HasSubstr("duplicate register name 'mode'"));
  std::string wide = one_register;
  wide.replace(wide.find("max = 3"), 7, "max = 300");
  EXPECT_THAT(error_for(wide), HasSubstr(".toml:11: 'register[0].max' = 300 is out of range [0, 255]"));
  std::string typo = one_register;
  typo.replace(typo.find("unit ="), 6, "units =");
  EXPECT_THAT(error_for(typo), HasSubstr("missing key 'register[0].unit'"));
  std::string reset = one_register;
  reset.replace(reset.find("reset = 0"), 9, "reset = 9");
  EXPECT_THAT(error_for(reset), HasSubstr("'register[0].reset' = 9 is out of range [0, 3]"));
}

TEST(RegisterMap, DocsTableIsInStepWithTheDataFile) {
  const std::string doc = read_text(std::filesystem::path(DOFBOX_SOURCE_DIR) / "docs" / "registers.md");
  const std::string table = RegisterMap::shipped().markdown_table();
  EXPECT_NE(doc.find(table), std::string::npos)
      << "docs/registers.md is out of date; its table must be:\n" << table;
}

#include "dofbox/module/module_parameters.hpp"

#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/data_file.hpp"
#include "dofbox/base/errors.hpp"

using ::testing::HasSubstr;

namespace {

std::string shipped_text() {
  std::ifstream in(dofbox::data_directory() / "module.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes a variant of the shipped file and returns the loader's error message.
std::string error_for(const std::string& text) {
  // One file per test: ctest runs tests in parallel processes.
  const auto path = std::filesystem::temp_directory_path() /
                    (std::string("dofbox_module_test_") +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".toml");
  {
    std::ofstream out(path);
    out << text;
  }
  try {
    dofbox::load_module_parameters(path);
  } catch (const dofbox::DataError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(ModuleParameters, ShippedFileCarriesTheHandoutNumbers) {
  const auto p = dofbox::nominal_module_parameters();
  EXPECT_DOUBLE_EQ(p.motor.nominal_voltage_V, 12.0);
  EXPECT_DOUBLE_EQ(p.motor.resistance_ohm, 8.71);
  EXPECT_DOUBLE_EQ(p.motor.torque_constant_Nm_per_A, 14.5e-3);
  EXPECT_DOUBLE_EQ(p.motor.inductance_H, 200e-6);
  EXPECT_DOUBLE_EQ(p.motor.rotor_inertia_kg_m2, 2.7e-7);
  EXPECT_DOUBLE_EQ(p.reducer.ratio, 192.0);
  EXPECT_DOUBLE_EQ(p.mechanics.mass_kg, 0.180);
  EXPECT_DOUBLE_EQ(p.mechanics.max_torque_Nm, 1.0);
  EXPECT_DOUBLE_EQ(p.mechanics.torque_margin, 0.15);
  EXPECT_NEAR(p.mechanics.range_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(p.bridge.pwm_min, -128);
  EXPECT_EQ(p.bridge.pwm_max, 127);
  EXPECT_DOUBLE_EQ(p.controller.tick_rate_Hz, 264.0);
  EXPECT_EQ(p.encoder.counts_per_motor_rev, 16);
  EXPECT_GE(p.reducer.static_friction_Nm, p.reducer.coulomb_friction_Nm);
  // 16 counts x 192 = 3072 counts per output turn.
  EXPECT_NEAR(p.encoder_rad_per_count(), 2 * std::numbers::pi / 3072, 1e-15);
}

TEST(ModuleParameters, EveryValueLineNamesItsSource) {
  std::istringstream in(shipped_text());
  std::string line;
  int line_number = 0;
  const std::regex value_line(R"(^\s*[a-z_A-Z0-9]+\s*=)");
  while (std::getline(in, line)) {
    ++line_number;
    if (!std::regex_search(line, value_line)) continue;
    const bool sourced = line.find("handout") != std::string::npos ||
                         line.find("assumption") != std::string::npos;
    EXPECT_TRUE(sourced) << "module.toml:" << line_number << " has no source: " << line;
  }
}

TEST(ModuleParameters, RejectsUnknownKeyWithFileAndLine) {
  std::string text = shipped_text();
  text.replace(text.find("[encoder]"), 9, "[encoder]\ncounts_per_turn = 16");
  const std::string message = error_for(text);
  EXPECT_THAT(message, HasSubstr("RejectsUnknownKeyWithFileAndLine.toml:"));
  EXPECT_THAT(message, HasSubstr("unknown key 'encoder.counts_per_turn'"));
}

TEST(ModuleParameters, RejectsMissingKey) {
  std::string text = shipped_text();
  const auto at = text.find("resistance_ohm");
  text.erase(at, text.find('\n', at) - at);
  EXPECT_THAT(error_for(text), HasSubstr("missing key 'motor.resistance_ohm'"));
}

TEST(ModuleParameters, RejectsOutOfRangeValue) {
  std::string text = shipped_text();
  // mNm typed where N m is expected: 14.5 instead of 0.0145.
  text.replace(text.find("0.0145"), 6, "14.5");
  const std::string message = error_for(text);
  EXPECT_THAT(message, HasSubstr("'motor.torque_constant_Nm_per_A' = 14.5 is out of range"));
}

TEST(ModuleParameters, RejectsStaticFrictionBelowDynamic) {
  std::string text = shipped_text();
  text.replace(text.find("static_friction_Nm = 0.65e-3"), 28, "static_friction_Nm = 0.1e-3");
  EXPECT_THAT(error_for(text), HasSubstr("must be >= reducer.coulomb_friction_Nm"));
}

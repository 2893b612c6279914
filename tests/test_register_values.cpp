#include "dofbox/lab/register_values.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"

using namespace dofbox;
using ::testing::HasSubstr;

namespace {
const RegisterMap& map() { return RegisterMap::shipped(); }
std::string refusal(const char* reg, const std::string& text, bool raw = false) {
  try {
    (void)checked_raw(map().at(reg), text, raw);
  } catch (const RangeError& e) {
    return e.what();
  }
  ADD_FAILURE() << reg << " accepted " << text;
  return "";
}
}  // namespace

TEST(RegisterValues, SiValuesTakeTheRegistersUnitOrItsAcceptedAlternative) {
  EXPECT_NEAR(parse_si_value(map().at("position_setpoint"), "30deg"), 0.5235988, 1e-6);
  EXPECT_NEAR(parse_si_value(map().at("position_setpoint"), "0.5 rad"), 0.5, 1e-12);
  EXPECT_NEAR(parse_si_value(map().at("watchdog_timeout"), "250ms"), 0.25, 1e-12);
  EXPECT_EQ(checked_raw(map().at("position_setpoint"), "30deg", false), 256);
  EXPECT_EQ(checked_raw(map().at("KP"), "0x20", true), 32);
}

TEST(RegisterValues, RefusalsNameTheRegisterTheValueAndTheLimits) {
  EXPECT_THAT(refusal("KP", "40000"), HasSubstr("KP: 40000 (40000) is outside the register's limits [0, 32767]; nothing sent"));
  EXPECT_THAT(refusal("position_setpoint", "100deg"), HasSubstr("[-90, 90] deg (raw -768..768)"));
  EXPECT_THAT(refusal("position_setpoint", "3 m"), HasSubstr("unknown unit 'm' (the register is in rad; deg is accepted)"));
  EXPECT_THAT(refusal("KP", "nan"), HasSubstr("KP: 'nan' is not finite"));
  EXPECT_THAT(refusal("KP", "0x20"), HasSubstr("KP: '0x20' is hexadecimal"));
  EXPECT_THAT(refusal("watchdog_timeout", "250 ms x"), HasSubstr("unknown unit 'ms x'"));
  EXPECT_THAT(refusal("KP", "12x", true), HasSubstr("KP: --raw '12x' is not an integer"));
  EXPECT_THAT(refusal("encoder_position", "0"), HasSubstr("register encoder_position is read-only"));
}

TEST(RegisterValues, ValuesReadAsRawAndSi) {
  EXPECT_EQ(value_text(map().at("device_id"), 219), "raw 219 (0xDB)");
  EXPECT_THAT(value_text(map().at("position_setpoint"), 256), HasSubstr("raw 256 = 0.523599 rad = 30 deg"));
}

#include "dofbox/dashboard/dashboard_messages.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace dofbox;
using ::testing::HasSubstr;

namespace {

const std::vector<std::uint8_t> kModules{0x10, 0x11, 0x12};

/// The refusal's text (the test fails when the message is accepted).
std::string refusal(const std::string& text, std::optional<std::int64_t>* id = nullptr) {
  try {
    (void)parse_dashboard_request(text, kModules);
  } catch (const RefusedRequest& e) {
    if (id) *id = e.id();
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return "";
}

}  // namespace

TEST(DashboardMessages, ASetOfAGainIsCheckedAndKeepsItsId) {
  const auto r = parse_dashboard_request(R"({"type":"set","id":7,"module":"0x11","register":"KP","value":"120"})", kModules);
  ASSERT_TRUE(r.id.has_value());
  EXPECT_EQ(*r.id, 7);
  const auto& set = std::get<SetRegisterRequest>(r.what);
  EXPECT_EQ(set.address, 0x11);
  EXPECT_EQ(set.reg->name, "KP");
  EXPECT_EQ(set.raw, 120);
}

TEST(DashboardMessages, AGainBeyondTheRegisterMapIsRefusedWithItsLimitsAndTheId) {
  std::optional<std::int64_t> id;
  const std::string e = refusal(R"({"type":"set","id":3,"module":"0x10","register":"KP","value":"40000"})", &id);
  EXPECT_THAT(e, HasSubstr("KP: 40000"));
  EXPECT_THAT(e, HasSubstr("outside the register's limits [0, 32767]; nothing sent"));
  EXPECT_EQ(id, std::optional<std::int64_t>(3));
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":"KpDivPos","value":16})"),
              HasSubstr("KpDivPos: 16 (16) is outside the register's limits [0, 15]"));
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":"KD","value":"-1"})"), HasSubstr("KD: -1"));
}

TEST(DashboardMessages, AnUnknownRegisterIsRefusedListingTheKnownOnes) {
  const std::string e = refusal(R"({"type":"set","module":"0x10","register":"Kp","value":"1"})");
  EXPECT_THAT(e, HasSubstr("Kp"));
  EXPECT_THAT(e, HasSubstr("KP"));  // the list of known names
}

TEST(DashboardMessages, RegistersThePageDoesNotWriteAreRefusedByName) {
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":"watchdog_timeout","value":"0"})"),
              HasSubstr("register watchdog_timeout is not written from the dashboard"));
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":"encoder_position","value":"0"})"),
              HasSubstr("register encoder_position is not written from the dashboard"));
}

TEST(DashboardMessages, PositionsTakeDegreesAndRadiansAndRefuseOtherUnits) {
  const auto deg = parse_dashboard_request(R"({"type":"set","module":16,"register":"position_setpoint","value":"30deg"})", kModules);
  EXPECT_EQ(std::get<SetRegisterRequest>(deg.what).raw, 256);  // 30 deg at 0.117 deg per count
  EXPECT_EQ(std::get<SetRegisterRequest>(deg.what).address, 0x10);
  const auto rad = parse_dashboard_request(R"({"type":"set","module":"0x10","register":"position_setpoint","value":"0.5236 rad"})", kModules);
  EXPECT_EQ(std::get<SetRegisterRequest>(rad.what).raw, 256);
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":"position_setpoint","value":"30 furlongs"})"),
              HasSubstr("position_setpoint: unknown unit 'furlongs' (the register is in rad; deg is accepted)"));
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":"position_setpoint","value":"120deg"})"),
              HasSubstr("outside the register's limits [-90, 90] deg"));
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":"pwm_limit","value":"lots"})"),
              HasSubstr("pwm_limit: 'lots' is not a number"));
}

TEST(DashboardMessages, ModesByNameOrNumberOnly) {
  const auto r = parse_dashboard_request(R"({"type":"set","module":"0x10","register":"mode","value":"position"})", kModules);
  EXPECT_EQ(std::get<SetRegisterRequest>(r.what).raw, 3);
  const auto n = parse_dashboard_request(R"({"type":"set","module":"0x10","register":"mode","value":1})", kModules);
  EXPECT_EQ(std::get<SetRegisterRequest>(n.what).raw, 1);
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":"mode","value":"turbo"})"),
              HasSubstr("mode: 'turbo' is not a mode (off, pwm, speed, position, or 0..3)"));
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":"mode","value":"4"})"), HasSubstr("is not a mode"));
}

TEST(DashboardMessages, AModuleNotFoundByTheScanIsRefused) {
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x20","register":"KP","value":"1"})"),
              HasSubstr("module 0x20 is not on this bus (the scan found: 0x10 0x11 0x12)"));
  EXPECT_THAT(refusal(R"({"type":"set","module":"sixteen","register":"KP","value":"1"})"),
              HasSubstr("module 'sixteen' is not an I2C address"));
}

TEST(DashboardMessages, MalformedMessagesAreRefusedInWords) {
  EXPECT_THAT(refusal("{\"type\":\"set\""), HasSubstr("message is not JSON"));
  EXPECT_THAT(refusal("[1,2,3]"), HasSubstr("message is not a JSON object"));
  EXPECT_THAT(refusal(R"({"id":1})"), HasSubstr("message has no \"type\""));
  EXPECT_THAT(refusal(R"({"type":"launch"})"), HasSubstr("unknown message type 'launch' (set, step, stop_all, refresh)"));
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","value":"1"})"), HasSubstr("set message: field 'register' missing"));
  EXPECT_THAT(refusal(R"({"type":"set","module":"0x10","register":["KP"],"value":"1"})"),
              HasSubstr("field 'register' must be a string or a number"));
  EXPECT_THAT(refusal(R"({"type":"stop_all","id":"seven"})"), HasSubstr("field 'id' must be an integer"));
  EXPECT_THAT(refusal(std::string(kMaxMessageBytes + 1, ' ')), HasSubstr("refused unread (at most 4096)"));
  EXPECT_THAT(refusal("\xff\xfe not text"), HasSubstr("message is not JSON"));
}

TEST(DashboardMessages, AStepHasASizeInDegreesAndADurationInRange) {
  const auto r = parse_dashboard_request(R"({"type":"step","module":"0x12","size":"-10deg","duration":"400ms"})", kModules);
  const auto& s = std::get<StepRequest>(r.what);
  EXPECT_EQ(s.address, 0x12);
  EXPECT_EQ(s.size_counts, -85);  // 10 deg / 0.1172 deg per count
  EXPECT_DOUBLE_EQ(s.duration_s, 0.4);
  EXPECT_THAT(refusal(R"({"type":"step","module":"0x12","size":"0deg","duration":"0.4"})"),
              HasSubstr("step size: 0deg is 0 counts"));
  EXPECT_THAT(refusal(R"({"type":"step","module":"0x12","size":"10deg","duration":"10 s"})"),
              HasSubstr("step duration: 10 s is outside 0.05 .. 5 s"));
  EXPECT_THAT(refusal(R"({"type":"step","module":"0x12","size":"10deg","duration":"soon"})"),
              HasSubstr("step duration: 'soon' is not a time"));
  EXPECT_THAT(refusal(R"({"type":"step","module":"0x12","size":"10 parsecs","duration":"0.4"})"),
              HasSubstr("step size: position_setpoint: unknown unit 'parsecs'"));
}

TEST(DashboardMessages, RepliesAndRefusalsAreJsonWithTheirId) {
  const auto reply = nlohmann::json::parse(reply_message(5, "module 0x10 KP <- raw 120"));
  EXPECT_EQ(reply["type"], "reply");
  EXPECT_EQ(reply["id"], 5);
  const auto refused = nlohmann::json::parse(refusal_message(std::nullopt, "bad \xff byte"));
  EXPECT_EQ(refused["type"], "refused");
  EXPECT_TRUE(refused["id"].is_null());
  EXPECT_THAT(refused["error"].get<std::string>(), HasSubstr("bad"));
}

TEST(DashboardMessages, SamplesCarryEveryModuleAtTheSameTimes) {
  SampleBatch b;
  b.modules = {0x10, 0x11};
  b.time_s = {1.0, 1.01};
  b.values = {{{1.0, 2.0, 0.1, 10}, {3.0, 4.0, 0.2, -20}}, {{1.5, 2.0, 0.15, 11}, {3.5, 4.0, 0.25, -21}}};
  const auto j = nlohmann::json::parse(samples_message(b));
  EXPECT_EQ(j["type"], "samples");
  EXPECT_EQ(j["t"].size(), 2u);
  EXPECT_EQ(j["modules"]["0x11"]["pwm"][1], -21);
  EXPECT_DOUBLE_EQ(j["modules"]["0x10"]["position_deg"][1].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["modules"]["0x11"]["current_A"][0].get<double>(), 0.2);
}

#include "dofbox/dashboard/dashboard_bench.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dofbox/analysis/pd_design.hpp"
#include "dofbox/bus/module_commands.hpp"
#include "dofbox/lab/bench_connection.hpp"
#include "results_test_support.hpp"

using namespace dofbox;
using ::testing::HasSubstr;

namespace {

/// The simulated bench with the dashboard's bus side on it; what it publishes is kept.
struct DashboardOnTheSimulatedBench {
  explicit DashboardOnTheSimulatedBench(int modules = 2) : bench(options(modules)) {
    std::vector<std::string> notes;
    test::TempDir empty("dashboard-model");
    DashboardBenchHooks hooks;
    hooks.publish = [this](const std::string& m) { published.push_back(nlohmann::json::parse(m)); };
    hooks.stop_requested = [this] { return stop; };
    dash = std::make_unique<DashboardBench>(bench, choose_step_model(empty.path(), notes), DashboardBenchOptions{},
                                            hooks);
  }
  static BenchOptions options(int modules) {
    BenchOptions o;
    o.simulated_modules = modules;
    return o;
  }
  std::string run(const std::string& text) {
    try {
      return dash->execute(parse_dashboard_request(text, dash->modules()));
    } catch (const RefusedRequest& e) {
      return std::string("refused: ") + e.what();
    }
  }
  std::vector<nlohmann::json> of_type(const std::string& type) const {
    std::vector<nlohmann::json> out;
    for (const auto& m : published) {
      if (m["type"] == type) out.push_back(m);
    }
    return out;
  }
  /// The gains exercise 5 designs for the model plant (15 Hz, 15 % overshoot).
  PidGains designed_gains() const {
    const StepModel& m = dash->model();
    return quantise_pd(design_pd_sampled(m.plant, PdSpec{}), m.tick_period_s);
  }

  BenchConnection bench;
  std::unique_ptr<DashboardBench> dash;
  std::vector<nlohmann::json> published;
  bool stop{false};
};

}  // namespace

TEST(DashboardBench, SamplesEveryModuleAtFiftyOrMorePerSecondOfBenchTime) {
  DashboardOnTheSimulatedBench d(6);
  ASSERT_EQ(d.dash->modules().size(), 6u);
  const double t0 = d.bench.clock().now_s();
  while (d.bench.clock().now_s() - t0 < 0.5) d.dash->sample();
  const double rate = static_cast<double>(d.dash->samples_taken()) / (d.bench.clock().now_s() - t0);
  EXPECT_GE(rate, 50.0);
  const auto batches = d.of_type("samples");
  ASSERT_FALSE(batches.empty());
  EXPECT_EQ(batches.back()["modules"].size(), 6u);
  for (const char* q : {"position_deg", "setpoint_deg", "current_A", "pwm"}) {
    EXPECT_EQ(batches.back()["modules"]["0x15"][q].size(), batches.back()["t"].size()) << q;
  }
}

TEST(DashboardBench, AGainIsWrittenAndReadBack) {
  DashboardOnTheSimulatedBench d;
  const std::string reply = d.run(R"({"type":"set","id":1,"module":"0x11","register":"KP","value":"120"})");
  EXPECT_THAT(reply, HasSubstr("module 0x11 KP <- raw 120 (0x78); read back raw 120"));
  EXPECT_EQ(d.bench.bus().get_raw(0x11, "KP"), 120);
  ASSERT_FALSE(d.of_type("registers").empty());
  EXPECT_EQ(d.of_type("registers").back()["modules"]["0x11"]["KP"], 120);
}

TEST(DashboardBench, ASetpointBeyondTheModulesOwnLimitsIsRefusedAndNothingChanges) {
  DashboardOnTheSimulatedBench d;
  ModuleBus& bus = d.bench.bus();
  bus.set_raw(0x10, "position_max", 256);  // 30 deg
  const auto before = bus.get_raw(0x10, "position_setpoint");
  EXPECT_THAT(d.run(R"({"type":"set","module":"0x10","register":"position_setpoint","value":"45deg"})"),
              HasSubstr("refused: position_setpoint: 45 deg is outside module 0x10's position_min/max [-90, 30] deg; "
                        "nothing sent"));
  EXPECT_EQ(bus.get_raw(0x10, "position_setpoint"), before);
  bus.set_raw(0x10, "pwm_limit", 40);
  EXPECT_THAT(d.run(R"({"type":"set","module":"0x10","register":"pwm_setpoint","value":"60"})"),
              HasSubstr("pwm_setpoint: 60 is beyond module 0x10's pwm_limit of 40; nothing sent"));
  EXPECT_EQ(bus.get_raw(0x10, "pwm_setpoint"), 0);
}

TEST(DashboardBench, PositionModeArmsTheWatchdogAndHoldsWhereTheOutputStands) {
  DashboardOnTheSimulatedBench d;
  ModuleBus& bus = d.bench.bus();
  EXPECT_EQ(bus.get_raw(0x10, "watchdog_timeout"), 0);
  bus.set_raw(0x10, "position_setpoint", 300);  // far from where the output stands, in mode off
  const std::string reply = d.run(R"({"type":"set","module":"0x10","register":"mode","value":"position"})");
  EXPECT_THAT(reply, HasSubstr("mode <- position (3), holding where it stands"));
  EXPECT_THAT(reply, HasSubstr("read back position (3)"));
  EXPECT_EQ(bus.get_raw(0x10, "watchdog_timeout"), 500);
  EXPECT_NEAR(static_cast<double>(bus.get_raw(0x10, "position_setpoint")),
              static_cast<double>(bus.get_raw(0x10, "encoder_position")), 2.0);
}

TEST(DashboardBench, PwmModeStartsFromAZeroSetpoint) {
  DashboardOnTheSimulatedBench d;
  ModuleBus& bus = d.bench.bus();
  bus.set_raw(0x11, "pwm_setpoint", 90);
  EXPECT_THAT(d.run(R"({"type":"set","module":"0x11","register":"mode","value":"pwm"})"),
              HasSubstr("mode <- pwm (1), from a zero setpoint"));
  EXPECT_EQ(bus.get_raw(0x11, "pwm_setpoint"), 0);
  EXPECT_EQ(bus.get_raw(0x11, "watchdog_timeout"), 500);
}

TEST(DashboardBench, AStepIsMeasuredAndDrawnWithTheModelsPrediction) {
  DashboardOnTheSimulatedBench d;
  program_gains(d.bench.bus(), 0x10, d.designed_gains());
  const std::string reply = d.run(R"({"type":"step","id":4,"module":"0x10","size":"10deg","duration":"0.4s"})");
  EXPECT_THAT(reply, HasSubstr("step of 9.96 deg on module 0x10: rise time"));  // 85 counts
  const auto results = d.of_type("step_result");
  ASSERT_EQ(results.size(), 1u);
  const auto& r = results[0];
  EXPECT_EQ(r["status"], "ok") << r["reasons"].dump();
  const double rise = r["measured"]["rise_time_s"].get<double>();
  const double model_rise = r["predicted"]["rise_time_s"].get<double>();
  // A hand bound: 80 % of 85 counts cannot go faster than at full PWM (127) on a plant
  // twice as fast as the model's (K counts per PWM second); the step saturates the PWM.
  const double fastest_s = 0.8 * 85 / (2 * d.dash->model().plant.K * 127);
  EXPECT_GT(rise, fastest_s);
  EXPECT_LT(rise, 0.4);
  EXPECT_NEAR(rise, model_rise, 0.3 * model_rise);
  EXPECT_EQ(r["time_s"].size(), r["position_deg"].size());
  EXPECT_EQ(r["time_s"].size(), r["predicted_deg"].size());
  EXPECT_NEAR(r["target_deg"].get<double>() - r["start_deg"].get<double>(), 10.0, 1.0);
  EXPECT_NEAR(r["position_deg"].back().get<double>(), r["target_deg"].get<double>(), 0.5);
  EXPECT_THAT(r["model"].get<std::string>(), HasSubstr("nominal module"));
  EXPECT_EQ(d.bench.bus().get_raw(0x10, "watchdog_timeout"), 500);
}

TEST(DashboardBench, AStepBeyondTheModulesLimitsIsRefusedBeforeAnythingMoves) {
  DashboardOnTheSimulatedBench d;
  ModuleBus& bus = d.bench.bus();
  bus.set_raw(0x10, "position_max", 50);
  EXPECT_THAT(d.run(R"({"type":"step","module":"0x10","size":"20deg","duration":"0.2"})"),
              HasSubstr("outside module 0x10's position_min/max"));
  EXPECT_EQ(bus.get_raw(0x10, "mode"), 0);
  EXPECT_TRUE(d.of_type("step_result").empty());
}

TEST(DashboardBench, AStopRequestEndsAStepAndStopAllTurnsEveryMotorOff) {
  DashboardOnTheSimulatedBench d;
  program_gains(d.bench.bus(), 0x10, d.designed_gains());
  d.stop = true;
  EXPECT_THAT(d.run(R"({"type":"step","module":"0x10","size":"10deg","duration":"2"})"),
              HasSubstr("stopped by a stop-all"));
  d.stop = false;
  d.run(R"({"type":"set","module":"0x11","register":"mode","value":"position"})");
  EXPECT_THAT(d.run(R"({"type":"stop_all","id":9})"), HasSubstr("every motor off (2 modules)"));
  EXPECT_EQ(d.bench.bus().get_raw(0x10, "mode"), 0);
  EXPECT_EQ(d.bench.bus().get_raw(0x11, "mode"), 0);
}

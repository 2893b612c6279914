// Exercise 6's protocol on the simulated bench behind a real pseudo-terminal: exercise
// 5's gains programmed through the bus; the small step follows the linear prediction,
// the large one saturates and follows the saturating prediction; the module is left off.
#include "dofbox/protocols/step_response_exercise.hpp"

#include <sstream>

#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/lab/simulated_operator.hpp"
#include "dofbox/module/register_map.hpp"
#include "dofbox/protocols/pd_design_exercise.hpp"
#include "dofbox/results/summary_json.hpp"
#include "pty_bench_support.hpp"
#include "results_test_support.hpp"

using namespace dofbox;

namespace {

StepResponseDesign design_from_ex05() {
  std::ostringstream out;
  const PdDesignRun run = run_pd_design(out, [](const std::string&) {}, PdDesignProtocol{}, {0.8, "test"});
  StepResponseDesign d;
  d.gains = run.design.gains;
  d.plant = run.design.plant;
  d.tick_period_s = run.design.tick_period_s;
  d.predicted_bandwidth_Hz = run.design.prediction.bandwidth_Hz;
  d.predicted_first_order_Hz = run.design.prediction.step.bandwidth_Hz;
  d.predicted_overshoot_pct = run.design.prediction.step.overshoot_pct;
  d.predicted_rise_time_s = run.design.prediction.step.rise_time_s;
  d.source = "test";
  return d;
}

}  // namespace

TEST(StepResponseExercise, MissingEx05SummarySaysWhatToRun) {
  test::TempDir dir("ex06-missing");
  try {
    load_step_response_design(dir / "ex05_pd_design" / "summary.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("run ex05_pd_design first"), std::string::npos);
  }
  StepResponseProtocol p = StepResponseProtocol::handout(true);
  EXPECT_EQ(p.amplitudes_counts, (std::vector<int>{3, 30, 300}));
  p.amplitudes_counts = {3, 1401};
  EXPECT_THROW(p.validate(), RangeError);
}

TEST(StepResponseExercise, SmallStepIsLinearLargeStepSaturates) {
  test::PtyBench bench("");
  std::ostringstream log;
  SimulatedOperator op(bench.simulated(), &log, 5);
  ProtocolContext context = ProtocolContext::from_parts(bench.bus(), op, bench.clock(), log);
  const StepResponseDesign design = design_from_ex05();
  StepResponseProtocol protocol;
  protocol.amplitudes_counts = {3, 300};

  test::TempDir dir("ex06");
  ResultFolder folder(dir.path(), "ex06_step_response", true);
  ResultWriter writer(folder, step_response_columns(), step_response_parameters(protocol, design), Provenance{});
  const auto m = run_step_response_exercise(context, writer, 0x10, design, protocol);

  ASSERT_EQ(m.size(), 2u);
  // A 3-count step is read in whole counts: the measured 63 % crossing (1.9 counts) is
  // where the trace steps from 1 to 2, i.e. where the true response passes 1.5 or 2.5
  // counts (50 % or 83 % of the step), give or take one 264 Hz sample h. For a first-order
  // loop of time constant tau that is 0.69 tau - h ... 1.79 tau + h, so the measured
  // first-order bandwidth can lie anywhere in about 0.46x ... 3.2x the prediction at
  // tau ~ 10 ms. The window below lies inside that range. It cannot be tightened with a
  // larger step either: one of 30 counts, far from saturating, reads much slower than
  // the linear prediction (the nonlinearity handout 5.4.2.2.2 asks students to explain).
  EXPECT_GE(m[0].bandwidth_Hz, 0.5 * design.predicted_first_order_Hz);
  EXPECT_LE(m[0].bandwidth_Hz, 2.0 * design.predicted_first_order_Hz);
  EXPECT_LT(m[0].saturated_fraction, 0.05);
  const double rad_per_count = 2 * M_PI / 3072;
  EXPECT_LE(std::abs(m[0].steady_state_error_rad), 1.01 * rad_per_count);
  EXPECT_GT(m[1].saturated_fraction, 0.3);
  EXPECT_LT(m[1].bandwidth_Hz, 0.3 * design.predicted_first_order_Hz);
  EXPECT_NEAR(m[1].bandwidth_Hz / m[1].saturating_bandwidth_Hz, 1.0, 0.2);
  // The gains really are in the module, and it is off at the end.
  EXPECT_EQ(bench.bus().get_raw(0x10, "KP"), design.gains.KP);
  EXPECT_EQ(bench.bus().get_raw(0x10, "KD"), design.gains.KD);
  EXPECT_EQ(bench.bus().get_raw(0x10, "mode"), static_cast<std::int64_t>(ControlMode::off));

  const auto summary = read_summary_json(folder.summary_path());
  EXPECT_EQ(summary["provenance"]["status"], "complete");
  EXPECT_EQ(summary["status"], "ok") << summary["suspect_reasons"].dump();
  EXPECT_EQ(summary["results"]["amplitude_counts"]["value"], nlohmann::json::array({3.0, 300.0}));
  EXPECT_GT(test::read_lines(folder.csv_path()).size(), 2 * 100u);  // every bus sample of 2 x 0.4 s
}

TEST(StepResponseExercise, PlausibilityTripsOnABadRun) {
  const StepResponseDesign design = design_from_ex05();
  StepResponseProtocol protocol;
  const double rad_per_count = 2 * M_PI / 3072;
  // Plausible measurements: bandwidth near the prediction, a few % overshoot.
  auto good_step = [&](int amplitude) {
    StepResponseMeasurement m;
    m.amplitude_counts = amplitude;
    m.bandwidth_Hz = design.predicted_first_order_Hz;
    m.overshoot_pct = 5.0;
    m.rise_time_s = amplitude < 100 ? 0.02 : 0.16;  // a large step is slewed by the PWM limit
    m.steady_state_error_rad = rad_per_count;
    return m;
  };
  std::vector<StepResponseMeasurement> measured{good_step(3), good_step(300)};
  Plausibility ok;
  check_step_response(ok, measured, design, protocol, rad_per_count);
  EXPECT_FALSE(ok.suspect()) << ok.reasons().front();

  // A bad run: the small step's bandwidth zero (it never moved) and no rise; the large
  // one overshoots 250 %, "rises" in 0.1 ms (faster than full PWM allows) and stops
  // 40 counts short.
  measured[0].bandwidth_Hz = 0.0;
  measured[0].rise_time_s = NAN;
  measured[1].overshoot_pct = 250.0;
  measured[1].rise_time_s = 1e-4;
  measured[1].steady_state_error_rad = 40 * rad_per_count;
  Plausibility p;
  check_step_response(p, measured, design, protocol, rad_per_count);
  std::vector<std::string> failed;
  for (const PlausibilityCheck& c : p.checks()) {
    if (!c.passed) failed.push_back(c.name);
  }
  EXPECT_EQ(failed, (std::vector<std::string>{"step3_bandwidth_hz", "step3_rise_time_s", "step300_overshoot_pct",
                                              "step300_rise_time_s", "step300_steady_state_error_counts",
                                              "smallest_step_vs_ex05"}));
  EXPECT_NE(p.reasons()[1].find("never rose towards its setpoint"), std::string::npos);
}

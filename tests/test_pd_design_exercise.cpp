// Exercise 5 at the desk: where the efficiency comes from, the design printed step by
// step and verified on the bit-exact firmware, the results exercise 6 reads, and the
// error a spec that cannot be met gives.
#include "dofbox/protocols/pd_design_exercise.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fmt/format.h>

#include "dofbox/analysis/pd_design.hpp"
#include "dofbox/protocols/step_response_exercise.hpp"
#include "dofbox/results/summary_json.hpp"
#include "results_test_support.hpp"

using namespace dofbox;
using ::testing::HasSubstr;

namespace {

std::function<void(const std::string&)> numbered_steps(std::ostream& out) {
  auto n = std::make_shared<int>(0);
  return [n, &out](const std::string& text) { out << "\nStep " << ++*n << ": " << text << "\n"; };
}

}  // namespace

// Where the efficiency comes from: tests/test_upstream_result.cpp (choose_efficiency).

TEST(PdDesignExercise, DesignVerifiedOnTheFirmwareAndReadBackByExercise6) {
  std::ostringstream out;
  PdDesignProtocol protocol;
  const PdDesignRun run = run_pd_design(out, numbered_steps(out), protocol, {0.8, "test"});
  const std::string text = out.str();
  EXPECT_NE(text.find("Step 1: plant POS/PWM with the 5.52 g m^2 load, efficiency 0.800 (test)"), std::string::npos);
  EXPECT_NE(text.find("Step 6: check on the bit-exact firmware"), std::string::npos);
  EXPECT_GE(run.design.prediction.bandwidth_Hz, 15.0);
  // The small step stays linear (within one count of the target, little overshoot);
  // the large one saturates the PWM most of the way.
  EXPECT_LT(run.small.saturated_fraction, 0.05);
  EXPECT_LE(run.small_metrics.overshoot_pct, 50.0 + 1e-9);  // 1 count of a 2-count step
  EXPECT_GT(run.large.saturated_fraction, 0.2);
  EXPECT_LT(run.large_metrics.bandwidth_Hz, run.design.prediction.step.bandwidth_Hz);
  EXPECT_EQ(run.linear_unit_step.time_s.size(), run.small.time_s.size());

  test::TempDir dir("ex05");
  ResultFolder folder(dir.path(), "ex05_pd_design", true);
  {
    ResultWriter writer(folder, pd_design_columns(), pd_design_parameters(protocol, {0.8, "test"}), Provenance{});
    write_pd_design_results(writer, run);
  }
  const auto summary = read_summary_json(folder.summary_path());
  EXPECT_EQ(summary["parameters"]["efficiency_source"], "test");
  EXPECT_EQ(summary["status"], "ok") << summary["suspect_reasons"].dump();
  EXPECT_DOUBLE_EQ(summary["results"]["KP"]["value"].get<double>(), run.design.gains.KP);
  const StepResponseDesign design = load_step_response_design(folder.summary_path());
  EXPECT_EQ(design.gains.KP, run.design.gains.KP);
  EXPECT_EQ(design.gains.KpDivPos, run.design.gains.KpDivPos);
  EXPECT_EQ(design.gains.KD, run.design.gains.KD);
  EXPECT_EQ(design.gains.KdDivPos, run.design.gains.KdDivPos);
  EXPECT_DOUBLE_EQ(design.plant.K, run.design.plant.K);
  EXPECT_DOUBLE_EQ(design.predicted_first_order_Hz, run.design.prediction.step.bandwidth_Hz);
  EXPECT_EQ(test::read_lines(folder.csv_path()).size(), run.small.time_s.size() + 1);
}

TEST(PdDesignExercise, UnmeetableSpecNamesTheRequirement) {
  std::ostringstream out;
  PdDesignProtocol protocol;
  protocol.design.spec.bandwidth_Hz = 80.0;
  try {
    run_pd_design(out, numbered_steps(out), protocol, {0.8, "test"});
    FAIL() << "80 Hz should not be reachable";
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("the spec cannot be met: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("requirement 'overshoot <= 15 %' fails by"), std::string::npos) << e.what();
  }
}

TEST(PdDesignExercise, PlausibilityPassesOnTheDesignAndTripsOnABadOne) {
  std::ostringstream out;
  const PdDesignRun run = run_pd_design(out, numbered_steps(out), PdDesignProtocol{}, {0.8, "test"});
  Plausibility ok;
  check_pd_design(ok, run);
  EXPECT_FALSE(ok.suspect()) << ok.reasons().front();

  // A constructed bad design: efficiency above 1, bandwidth below the spec, overshoot
  // above it, a pole outside the unit circle, the firmware check far from the prediction.
  PdDesignRun bad = run;
  bad.design.model.efficiency = 1.3;
  bad.design.prediction.bandwidth_Hz = 9.0;
  bad.design.prediction.step.overshoot_pct = 40.0;
  bad.design.prediction.phase_margin_deg = -5.0;
  bad.design.prediction.closed_loop_poles_z = {{1.02, 0.0}};
  bad.design.friction_deadband_counts = -1.0;
  bad.small_metrics.bandwidth_Hz = 0.1 * run.design.prediction.step.bandwidth_Hz;
  Plausibility p;
  check_pd_design(p, bad);
  std::vector<std::string> failed;
  for (const PlausibilityCheck& c : p.checks()) {
    if (!c.passed) failed.push_back(c.name);
  }
  EXPECT_EQ(failed, (std::vector<std::string>{"efficiency", "predicted_bandwidth_hz", "predicted_overshoot_pct",
                                              "predicted_phase_margin_deg", "stable",
                                              "predicted_friction_deadband_counts", "verify_sweep_bandwidth_hz",
                                              "verify_small_bandwidth_hz"}));

  test::TempDir dir("ex05-bad");
  ResultFolder folder(dir.path(), "ex05_pd_design", true);
  {
    ResultWriter writer(folder, pd_design_columns(), pd_design_parameters(PdDesignProtocol{}, {0.8, "test"}),
                        Provenance{});
    write_pd_design_results(writer, bad);
  }
  const auto summary = read_summary_json(folder.summary_path());
  EXPECT_EQ(summary["status"], "suspect");
  EXPECT_EQ(summary["results"]["plant_numerator"]["unit"], "counts_per_pwm_s");
}

// The spec's bandwidth is a -3 dB: the sine sweep measures it on the bit-exact firmware
// (the module without dry friction and backlash) close to the linear prediction, the
// full module's friction and backlash read lower, and the printout names the spec's
// definition and gives a verdict.
TEST(PdDesignExercise, TheSweepMeasuresTheSpecsMinus3dBOnTheFirmwareWithAVerdict) {
  std::ostringstream out;
  const PdDesignRun run = run_pd_design(out, numbered_steps(out), PdDesignProtocol{}, {0.8, "test"});
  const double predicted = run.design.prediction.bandwidth_Hz;
  EXPECT_NEAR(run.sweep.bandwidth_Hz, predicted, kVerifySweepTolerance * predicted);
  EXPECT_EQ(run.sweep.max_saturated_fraction, 0.0);
  EXPECT_GT(run.sweep.peak_gain, 0.9);  // well below the bandwidth the loop follows the sine
  EXPECT_LT(run.sweep_full_module.bandwidth_Hz, run.sweep.bandwidth_Hz);
  // The sweep's first points: gain near 1, lag small (an independent reading of the
  // closed loop far below its bandwidth: |T| = 1 - O((f/fb)^2)).
  ASSERT_FALSE(run.sweep.points.empty());
  EXPECT_NEAR(run.sweep.points.front().gain, 1.0, 0.05);
  EXPECT_LT(std::abs(run.sweep.points.front().phase_deg), 15.0);
  const std::string text = out.str();
  EXPECT_THAT(text, HasSubstr("the spec's bandwidth (-3 dB of the closed loop): "));
  EXPECT_THAT(text, HasSubstr("not the spec's -3 dB"));
  EXPECT_THAT(text, HasSubstr("quantisation makes it slower"));
  EXPECT_THAT(text, HasSubstr(fmt::format("the spec's bandwidth (-3 dB) on the firmware: {:.2f} Hz, spec >= 15 Hz: {}",
                                          run.sweep.bandwidth_Hz, run.sweep.bandwidth_Hz >= 15.0 ? "met" : "NOT met")));
}

#include "dofbox/dashboard/step_model.hpp"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dofbox/analysis/pd_design.hpp"
#include "results_test_support.hpp"

using namespace dofbox;
using ::testing::HasSubstr;

namespace {

/// A summary.json of `exercise` with the given results (each {"value": v}).
void write_summary(const std::filesystem::path& root, const std::string& exercise, const std::string& stamp,
                   const std::string& date, const std::map<std::string, double>& results) {
  const auto dir = stamp.empty() ? root / exercise : root / exercise / "runs" / stamp;
  std::filesystem::create_directories(dir);
  nlohmann::json j{{"exercise", exercise},
                   {"provenance", {{"date", date}, {"bench", stamp.empty() ? "simulated" : "/dev/ttyUSB0"}}}};
  for (const auto& [k, v] : results) j["results"][k] = {{"value", v}};
  std::ofstream(dir / "summary.json") << j.dump();
}

}  // namespace

TEST(StepModel, WithoutRunsTheNominalModuleWithTheHandoutsLoad) {
  test::TempDir root("step-model-none");
  std::vector<std::string> notes;
  const StepModel m = choose_step_model(root.path(), notes);
  EXPECT_FALSE(m.from_results);
  EXPECT_THAT(m.source, HasSubstr("nominal module"));
  EXPECT_DOUBLE_EQ(m.load_inertia_kg_m2, 5.52e-3);
  // The mechanical time constant with the load (facts: ~17-24 ms).
  EXPECT_GT(m.plant.tau_s, 0.010);
  EXPECT_LT(m.plant.tau_s, 0.040);
}

TEST(StepModel, Ex05sPlantIsPreferredAndTheNewestRunIsUsed) {
  test::TempDir root("step-model-ex05");
  write_summary(root.path(), "ex04_transfer_function", "", "2026-01-01T00:00:00Z",
                {{"identified_K", 900.0}, {"identified_tau_s", 0.03}});
  write_summary(root.path(), "ex05_pd_design", "", "2026-01-01T00:00:00Z",
                {{"plant_K", 1000.0}, {"plant_tau_s", 0.02}, {"tick_period_s", 1.0 / 264}});
  write_summary(root.path(), "ex05_pd_design", "20260102T000000Z", "2026-01-02T00:00:00Z",
                {{"plant_K", 1100.0}, {"plant_tau_s", 0.021}, {"load_inertia_kg_m2", 4e-3}});
  std::vector<std::string> notes;
  const StepModel m = choose_step_model(root.path(), notes);
  EXPECT_TRUE(m.from_results);
  EXPECT_DOUBLE_EQ(m.plant.K, 1100.0);
  EXPECT_DOUBLE_EQ(m.plant.tau_s, 0.021);
  EXPECT_DOUBLE_EQ(m.load_inertia_kg_m2, 4e-3);
  EXPECT_THAT(m.source, HasSubstr("ex05_pd_design's plant"));
  EXPECT_THAT(m.source, HasSubstr("20260102T000000Z"));
}

TEST(StepModel, Ex04sIdentifiedPlantWhenEx05HasNone) {
  test::TempDir root("step-model-ex04");
  write_summary(root.path(), "ex05_pd_design", "", "2026-01-01T00:00:00Z", {{"KP", 3.0}});
  write_summary(root.path(), "ex04_transfer_function", "", "2026-01-01T00:00:00Z",
                {{"identified_K", 900.0}, {"identified_tau_s", 0.03}, {"plant_K", 1.0}, {"tau_s", 1.0}});
  std::vector<std::string> notes;
  const StepModel m = choose_step_model(root.path(), notes);
  EXPECT_DOUBLE_EQ(m.plant.K, 900.0);
  EXPECT_THAT(m.source, HasSubstr("identified plant"));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_THAT(notes[0], HasSubstr("no plant_K / plant_tau_s"));
}

TEST(StepModel, ThePredictionIsTheFirmwaresPdOnTheModelAndMeetsItsDesign) {
  test::TempDir root("step-model-predict");
  std::vector<std::string> notes;
  const StepModel m = choose_step_model(root.path(), notes);
  const PidGains gains = quantise_pd(design_pd_sampled(m.plant, PdSpec{}), m.tick_period_s);
  // A small step stays linear: the design's 15 Hz and 15 % hold (first-order estimate
  // of the step: f = 1 / (2 pi tau63), with some reserve for the quantisation).
  // A 2-count step: (Kp + Kp Td / h) x 2 stays below the PWM limit.
  const StepPrediction p = predict_step(m, gains, 2.0, 128.0, 0.4);
  EXPECT_LE(p.metrics.overshoot_pct, 16.0);
  EXPECT_GT(p.metrics.bandwidth_Hz, 10.0);
  EXPECT_NEAR(p.position_counts.back(), 2.0, 0.5);  // the integer PD rests within a count
  // A PWM limit of 20 slows a large step down: a longer rise time.
  const StepPrediction limited = predict_step(m, gains, 500.0, 20.0, 1.0);
  const StepPrediction free = predict_step(m, gains, 500.0, 128.0, 1.0);
  EXPECT_GT(limited.metrics.rise_time_s, 1.5 * free.metrics.rise_time_s);
}

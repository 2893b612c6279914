// Exercise 1's protocol end to end on the simulated bench behind a real pseudo-terminal
// (the simulated operator changes the loads): the module's drawn mesh efficiency and
// frictions are recovered, every sample is logged, and the module is left off.
#include "dofbox/protocols/efficiency_exercise.hpp"

#include <cmath>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/lab/simulated_operator.hpp"
#include "dofbox/module/register_map.hpp"
#include "dofbox/results/summary_json.hpp"
#include "pty_bench_support.hpp"
#include "results_test_support.hpp"

using namespace dofbox;

namespace {

/// Waits as an exercise does: in 50 ms slices with a bus read between them, so that the
/// module's watchdog (armed by the protocol) stays fed.
void keep_alive_waits(ProtocolContext& context, std::uint8_t address) {
  ModuleBus* bus = &context.bus;
  Clock* clock = &context.clock;
  context.wait = [bus, clock, address](double s) {
    while (s > 0.0) {
      const double slice = std::min(s, 0.05);
      clock->sleep_for(slice);
      s -= slice;
      if (s > 0.0) bus->get_raw(address, "status");
    }
  };
}

}  // namespace

TEST(EfficiencyExercise, HandoutProtocolHasSixLoadsOverSixtyDegrees) {
  const auto full = EfficiencyProtocol::handout(false);
  ASSERT_EQ(full.loads_Nm.size(), 6u);
  EXPECT_DOUBLE_EQ(full.loads_Nm.back(), 0.5);
  EXPECT_NEAR(full.sweep.range_rad, M_PI / 3, 1e-3);
  EXPECT_EQ(full.break_away_repetitions, 5);
  const auto quick = EfficiencyProtocol::handout(true);
  EXPECT_EQ(quick.loads_Nm.size(), 3u);
  EXPECT_EQ(quick.break_away_repetitions, 2);
  EXPECT_EQ(efficiency_columns().size(), 8u);
  EXPECT_DOUBLE_EQ(std::get<double>(efficiency_parameters(full, nominal_module_parameters()).at("reduction_ratio")), 192.0);
}

TEST(EfficiencyExercise, SimulatedBenchRecoversTheModulesEfficiencyAndFriction) {
  test::PtyBench bench("");
  std::ostringstream log;
  SimulatedOperator op(bench.simulated(), &log, 11);
  ProtocolContext context = ProtocolContext::from_parts(bench.bus(), op, bench.clock(), log);
  constexpr std::uint8_t kModule = 0x10;
  keep_alive_waits(context, kModule);
  EfficiencyProtocol protocol = EfficiencyProtocol::handout(true);
  protocol.loads_Nm = {0.0, 0.4};
  protocol.break_away_repetitions = 1;

  test::TempDir dir("ex01");
  ResultFolder folder(dir.path(), "ex01_reducer_efficiency", true);
  ResultWriter writer(folder, efficiency_columns(), efficiency_parameters(protocol, nominal_module_parameters()),
                      Provenance{"simulated"});
  const EfficiencyExerciseResult r = run_efficiency_exercise(context, writer, kModule, protocol, &bench.simulated());

  ReducerParameters truth;
  bench.simulated().with_module(kModule, [&](SimulatedModule& m) { truth = m.parameters().reducer; });
  EXPECT_NEAR(r.analysis.mesh_efficiency_lifting, truth.mesh_efficiency, 0.08);
  EXPECT_NEAR(r.analysis.dynamic_friction_Nm, truth.coulomb_friction_Nm, 0.3 * truth.coulomb_friction_Nm);
  ASSERT_EQ(r.break_away_Nm.size(), 2u);
  EXPECT_NEAR(r.static_friction_Nm, truth.static_friction_Nm, 0.3 * truth.static_friction_Nm);
  EXPECT_EQ(bench.bus().get_raw(kModule, "mode"), static_cast<std::int64_t>(ControlMode::off));
  EXPECT_NE(log.str().find("Step 3: Load 0.0 N m"), std::string::npos) << log.str();

  const auto summary = read_summary_json(folder.summary_path());
  EXPECT_EQ(summary["provenance"]["status"], "complete");
  EXPECT_DOUBLE_EQ(summary["results"]["truth_mesh_efficiency"]["value"].get<double>(), truth.mesh_efficiency);
  EXPECT_EQ(summary["results"]["load_amplitude_Nm"]["value"].size(), 2u);
  // One row per sample: up and down at two loads, 20 ms apart over +/-40 deg at 0.3 rad/s.
  EXPECT_GT(test::read_lines(folder.csv_path()).size(), 2 * 2 * 100u);
  // The columns in SI with the unit in the name: what the plot scripts and a student's
  // spreadsheet read (docs/results.md).
  EXPECT_EQ(test::read_lines(folder.csv_path()).front(),
            "load_amplitude_Nm,time_s,output_angle_rad,motor_current_A,direction,output_torque_Nm,motor_torque_Nm,"
            "efficiency");
}

TEST(EfficiencyExercise, HandoutRunRecoversTheTruthWithinItsStatedUncertaintyAndIsPlausible) {
  // The handout's protocol on the default kit's first module (seed 1, as ex01 runs), the
  // simulated operator placing each mass with a ruler's reading error: the placed loads
  // differ from the marks, the stated uncertainties include that, and they cover the
  // module's truth.
  test::PtyBench bench("");
  std::ostringstream log;
  SimulatedOperator op(bench.simulated(), &log, 1);
  ProtocolContext context = ProtocolContext::from_parts(bench.bus(), op, bench.clock(), log);
  constexpr std::uint8_t kModule = 0x10;
  keep_alive_waits(context, kModule);
  const EfficiencyProtocol protocol = EfficiencyProtocol::handout(false);
  test::TempDir dir("ex01-truth");
  ResultFolder folder(dir.path(), "ex01_reducer_efficiency", true);
  ResultWriter writer(folder, efficiency_columns(), efficiency_parameters(protocol, nominal_module_parameters()),
                      Provenance{"simulated"});
  const EfficiencyExerciseResult r = run_efficiency_exercise(context, writer, kModule, protocol, &bench.simulated());
  ReducerParameters truth;
  bench.simulated().with_module(kModule, [&](SimulatedModule& m) { truth = m.parameters().reducer; });
  const EfficiencyAnalysis& a = r.analysis;
  EXPECT_NEAR(a.mesh_efficiency_lifting, truth.mesh_efficiency, 3 * a.mesh_efficiency_lifting_sd);
  EXPECT_NEAR(a.mesh_efficiency_lowering, truth.mesh_efficiency, 3 * a.mesh_efficiency_lowering_sd);
  EXPECT_NEAR(a.dynamic_friction_Nm, truth.coulomb_friction_Nm, 3 * a.dynamic_friction_sd_Nm);
  // The break-away lies between two PWM steps (0.117 mN m at 9 V): the midpoint within a step.
  EXPECT_NEAR(r.static_friction_Nm, truth.static_friction_Nm, 0.0145 * 9.0 / 128 / 8.71 + 2 * r.static_friction_sd_Nm);
  EXPECT_GT(a.mesh_efficiency_lifting_sd_from_loads, 0.0);

  const auto summary = read_summary_json(folder.summary_path());
  const auto& placed = summary["results"]["truth_load_amplitude_Nm"]["value"];
  ASSERT_EQ(placed.size(), protocol.loads_Nm.size());
  const double load_sd = summary["results"]["load_amplitude_sd_Nm"]["value"].get<double>();
  EXPECT_NEAR(load_sd, 0.255 * 9.81 * op.ruler_reading_sd_m(), 1e-12);
  EXPECT_EQ(placed[0].get<double>(), 0.0) << "no mass for 0 N m";
  int off_mark = 0;
  for (std::size_t i = 1; i < placed.size(); ++i) {
    EXPECT_NEAR(placed[i].get<double>(), protocol.loads_Nm[i], 4 * load_sd);
    off_mark += placed[i].get<double>() != protocol.loads_Nm[i] ? 1 : 0;
  }
  EXPECT_EQ(off_mark, 5) << "every mass placed with a reading error";
  EXPECT_EQ(summary["status"], "ok") << summary["suspect_reasons"].dump();
  EXPECT_GE(summary["checks"].size(), 9u);
}

namespace {

/// Samples of the dry-friction model (efficiency_analysis.hpp) with the masses really at
/// `placed` while the program believes `marks`.
std::vector<EfficiencySample> bench_samples(const std::vector<double>& marks, const std::vector<double>& placed,
                                            double mu, double friction_Nm) {
  std::vector<EfficiencySample> out;
  for (std::size_t k = 0; k < marks.size(); ++k) {
    for (int direction : {+1, -1}) {
      for (int i = 0; i <= 100; ++i) {
        const double theta = -1.0 + 0.02 * i;
        const double m = placed[k] * std::cos(theta);
        const double motor_Nm = direction > 0 ? m / (192 * mu) + friction_Nm : m * mu / 192 - friction_Nm;
        // Deterministic "noise" of a few mA so that the fits have residuals.
        out.push_back({marks[k], theta, motor_Nm / 0.0145 + 0.003 * std::sin(7.3 * i + static_cast<double>(k)), direction});
      }
    }
  }
  return out;
}

EfficiencyExerciseResult analysed(const std::vector<EfficiencySample>& samples, double static_Nm) {
  EfficiencyExerciseResult r;
  r.analysis = analyse_efficiency(samples, 192, 0.0145, 0.05, 0.1745, 0.83e-3);
  r.break_away_Nm = {static_Nm, static_Nm * 1.02, static_Nm * 0.98, static_Nm};
  r.static_friction_Nm = static_Nm;
  r.static_friction_sd_Nm = 0.016 * static_Nm;
  return r;
}

std::vector<std::string> failed(const EfficiencyExerciseResult& r, const std::vector<EfficiencySample>& samples) {
  Plausibility p;
  check_efficiency_plausibility(p, r, samples, nominal_module_parameters());
  std::vector<std::string> names;
  for (const auto& c : p.checks()) {
    if (!c.passed) names.push_back(c.name);
  }
  return names;
}

}  // namespace

TEST(EfficiencyExercise, PlausibilityChecksTripOnConstructedBadRuns) {
  using ::testing::Contains;
  const std::vector<double> marks{0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  const auto good_samples = bench_samples(marks, marks, 0.8, 0.45e-3);
  const auto good = analysed(good_samples, 0.65e-3);
  EXPECT_TRUE(failed(good, good_samples).empty()) << ::testing::PrintToString(failed(good, good_samples));

  // The bench run of issue 12: the mass was never moved (it stayed off the bar), so the
  // current does not follow the marks: efficiency 1000 +/- 10000.
  const auto still = bench_samples(marks, std::vector<double>(6, 0.0), 0.8, 0.45e-3);
  const auto unmoved = analysed(still, 0.65e-3);
  const auto unmoved_failed = failed(unmoved, still);
  EXPECT_THAT(unmoved_failed, Contains("mass moved"));
  EXPECT_THAT(unmoved_failed, Contains("mesh efficiency lifting uncertainty"));

  // An efficiency above 1 (e.g. the current sense scaled wrong).
  auto gaining = good;
  gaining.analysis.mesh_efficiency_lifting = 1.2;
  EXPECT_THAT(failed(gaining, good_samples), Contains("mesh efficiency lifting"));
  gaining = good;
  gaining.analysis.mesh_efficiency_lowering = 0.0;
  EXPECT_THAT(failed(gaining, good_samples), Contains("mesh efficiency lowering"));
  // Negative friction, friction above the stall torque, stiction below the dynamic one.
  auto negative = good;
  negative.analysis.dynamic_friction_Nm = -0.1e-3;
  EXPECT_THAT(failed(negative, good_samples), Contains("dynamic friction"));
  auto stalled = good;
  stalled.static_friction_Nm = 20e-3;
  EXPECT_THAT(failed(stalled, good_samples), Contains("static friction"));
  auto slippery = good;
  slippery.static_friction_Nm = 0.2e-3;
  slippery.static_friction_sd_Nm = 0.01e-3;
  EXPECT_THAT(failed(slippery, good_samples), Contains("static above dynamic friction"));
  auto vague = good;
  vague.static_friction_sd_Nm = 1e-3;
  EXPECT_THAT(failed(vague, good_samples), Contains("static friction uncertainty"));
  vague = good;
  vague.analysis.dynamic_friction_sd_Nm = 1e-3;
  EXPECT_THAT(failed(vague, good_samples), Contains("dynamic friction uncertainty"));
}

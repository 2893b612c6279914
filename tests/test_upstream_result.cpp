// The results chain (issue 12): ex04, ex05 and ex06 read the NEWEST run of the exercise
// they depend on, bench or simulated, unless told (--from bench|simulated|PATH); the run
// used is recorded in the new run's provenance.inputs; a named file that is missing is
// an error. Real result folders written by the library (a bench run: ResultFolder with
// simulated = false, which creates runs/<stamp> and latest).
#include "dofbox/results/upstream_result.hpp"

#include <chrono>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/lab/cli_checks.hpp"
#include "dofbox/lab/upstream_input.hpp"
#include "dofbox/results/result_writer.hpp"
#include "results_test_support.hpp"
#include "robot_exercise_support.hpp"

using namespace dofbox;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

/// An ex01 run with efficiency `eta`, dated `date`: simulated (top level) or bench (runs/).
fs::path write_ex01(const fs::path& root, bool simulated, double eta, const std::string& date,
                    RunStatus status = RunStatus::complete) {
  ResultFolder folder(root, "ex01_reducer_efficiency", simulated,
                      std::chrono::system_clock::now() + std::chrono::seconds(simulated ? 0 : 1));
  Provenance provenance;
  provenance.bench = simulated ? "simulated" : "/dev/ttyUSB0";
  provenance.date_utc = date;
  ResultWriter out(folder, {{"load", "Nm"}}, ParameterSet{}, provenance);
  out.append({0.1});
  if (status == RunStatus::complete) {
    out.set_result("efficiency", eta, "");
    out.plausibility().positive_at_most("efficiency", eta, 1.0, "", "test");
    out.finish(status);
  } else if (status == RunStatus::failed) {
    out.finish(status, "end of input while asking for: Mass in place (Enter)");
  }  // else: the writer's destructor marks it interrupted, as a Ctrl-C does
  return folder.summary_path();
}

}  // namespace

TEST(UpstreamResult, NewestRunWinsBenchOrSimulated) {
  test::TempDir root("upstream");
  EXPECT_FALSE(find_upstream_result(root.path(), "ex01_reducer_efficiency", {}).has_value());
  const fs::path simulated = write_ex01(root.path(), true, 0.84, "2026-12-16T09:00:00Z");
  const fs::path bench = write_ex01(root.path(), false, 0.62, "2026-12-16T10:00:00Z");
  ASSERT_NE(simulated, bench);
  EXPECT_TRUE(fs::exists(root / "ex01_reducer_efficiency/latest/summary.json"));

  auto newest = find_upstream_result(root.path(), "ex01_reducer_efficiency", UpstreamChoice::parse(""));
  ASSERT_TRUE(newest);
  EXPECT_EQ(newest->summary_path, bench) << "the bench run is newer than the simulated one";
  EXPECT_EQ(newest->input.bench, "/dev/ttyUSB0");
  EXPECT_EQ(newest->input.date_utc, "2026-12-16T10:00:00Z");
  EXPECT_EQ(newest->input.status, "ok");
  EXPECT_EQ(newest->input.exercise, "ex01_reducer_efficiency");

  auto sim = find_upstream_result(root.path(), "ex01_reducer_efficiency", UpstreamChoice::parse("simulated"));
  ASSERT_TRUE(sim);
  EXPECT_EQ(sim->summary_path, simulated);
  auto named = find_upstream_result(root.path(), "ex01_reducer_efficiency", UpstreamChoice::parse(simulated.string()));
  ASSERT_TRUE(named);
  EXPECT_EQ(named->summary_path, simulated);
  // A run folder names its summary.json.
  EXPECT_EQ(find_upstream_result(root.path(), "ex01_reducer_efficiency",
                                 UpstreamChoice::parse(bench.parent_path().string()))
                ->summary_path,
            bench);

  // A newer simulated run (regenerated afterwards) wins again; an interrupted one is passed over.
  const fs::path resimulated = write_ex01(root.path(), true, 0.83, "2026-12-16T11:00:00Z");
  EXPECT_EQ(find_upstream_result(root.path(), "ex01_reducer_efficiency", {})->summary_path, resimulated);
  write_ex01(root.path(), false, 0.0, "", RunStatus::interrupted);  // date: now, later than all
  EXPECT_EQ(find_upstream_result(root.path(), "ex01_reducer_efficiency", {})->summary_path, resimulated);
  EXPECT_EQ(find_upstream_result(root.path(), "ex01_reducer_efficiency", UpstreamChoice::parse("bench"))->summary_path,
            bench);
}

TEST(UpstreamResult, ExplicitMissingOrForeignFileIsAnError) {
  test::TempDir root("upstream-missing");
  const fs::path simulated = write_ex01(root.path(), true, 0.84, "2026-12-16T09:00:00Z");
  EXPECT_THROW(find_upstream_result(root.path(), "ex01_reducer_efficiency", UpstreamChoice::parse("/typo.json")),
               Error);
  EXPECT_THROW(find_upstream_result(root.path(), "ex05_pd_design", UpstreamChoice::parse(simulated.string())), Error)
      << "ex01's summary is not ex05's";
  EXPECT_FALSE(find_upstream_result(root.path(), "ex01_reducer_efficiency", UpstreamChoice::parse("bench")));
  // On the command line: a usage error (exit 2) naming the file.
  std::string text = "/typo.json";
  EXPECT_THAT(upstream_from_check()(text), HasSubstr("/typo.json: no such summary.json"));
  text = "bench";
  EXPECT_EQ(upstream_from_check()(text), "");
}

TEST(UpstreamResult, Ex05UsesTheNewerBenchEx01AndRecordsItInItsProvenance) {
  test::TempDir root("upstream-ex05");
  write_ex01(root.path(), true, 0.84, "2026-12-16T09:00:00Z");
  const fs::path bench = write_ex01(root.path(), false, 0.62, "2026-12-16T10:00:00Z");
  auto o = test::open_exercise("ex05_pd_design", ExerciseBench::desk, {"--out", root.path().string()});
  const EfficiencyChoice eta = efficiency_input(*o->exercise, 0.0, "", 0.8);
  EXPECT_DOUBLE_EQ(eta.value, 0.62);
  EXPECT_EQ(eta.source, bench.string());
  EXPECT_THAT(o->out.str(), HasSubstr("input: ex01_reducer_efficiency: " + bench.string() + " (bench /dev/ttyUSB0"));
  ResultWriter& w = o->exercise->open_results({{"time", "s"}}, ParameterSet{});
  w.finish(RunStatus::complete);
  const auto summary = read_summary_json(o->exercise->folder().summary_path());
  const auto& inputs = summary["provenance"]["inputs"];
  ASSERT_EQ(inputs.size(), 1u);
  EXPECT_EQ(inputs[0]["exercise"], "ex01_reducer_efficiency");
  EXPECT_EQ(inputs[0]["path"], bench.string());
  EXPECT_EQ(inputs[0]["bench"], "/dev/ttyUSB0");
  EXPECT_EQ(inputs[0]["date"], "2026-12-16T10:00:00Z");
  EXPECT_EQ(inputs[0]["status"], "ok");
}

TEST(UpstreamResult, EfficiencyChoiceOptionThenEx01ThenNominal) {
  test::TempDir root("upstream-eta");
  std::ostringstream warnings;
  EXPECT_EQ(choose_efficiency(0.7, nullptr, false, 0.8, warnings).source, "--efficiency");
  const EfficiencyChoice none = choose_efficiency(0.0, nullptr, false, 0.8, warnings);
  EXPECT_DOUBLE_EQ(none.value, 0.8);
  EXPECT_THAT(none.source, HasSubstr("nominal"));
  EXPECT_TRUE(warnings.str().empty());
  const UpstreamResult good = read_upstream_result(write_ex01(root.path(), true, 0.83, "2026-12-16T09:00:00Z"));
  EXPECT_DOUBLE_EQ(choose_efficiency(0.0, &good, false, 0.8, warnings).value, 0.83);
  // An ex01 whose efficiency is impossible (the mass never moved: 1122): the nominal
  // with a warning when found by default, an error when named.
  const UpstreamResult bad = read_upstream_result(write_ex01(root.path(), true, 1122.6, "2026-12-16T09:30:00Z"));
  EXPECT_EQ(bad.input.status, "suspect");
  EXPECT_DOUBLE_EQ(choose_efficiency(0.0, &bad, false, 0.8, warnings).value, 0.8);
  EXPECT_THAT(warnings.str(), HasSubstr("has no usable results.efficiency (found 1122.6;"));
  try {
    choose_efficiency(0.0, &bad, true, 0.8, warnings);
    ADD_FAILURE() << "a named ex01 with an impossible efficiency was used";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("found 1122.6")) << "the refusal shows the value found";
  }
}

TEST(UpstreamResult, AFailedRunIsPassedOverUnlessNamedByItsPath) {
  test::TempDir root("upstream-failed");
  const fs::path good = write_ex01(root.path(), false, 0.62, "2026-12-16T10:00:00Z");
  const fs::path failed = write_ex01(root.path(), false, 0.0, "", RunStatus::failed);  // now: the newest
  const UpstreamResult read = read_upstream_result(failed);
  EXPECT_EQ(read.input.status, "failed");
  EXPECT_TRUE(read.unfinished());
  EXPECT_EQ(read.summary["provenance"]["status_reason"], "end of input while asking for: Mass in place (Enter)");
  EXPECT_EQ(find_upstream_result(root.path(), "ex01_reducer_efficiency", {})->summary_path, good);
  EXPECT_EQ(find_upstream_result(root.path(), "ex01_reducer_efficiency", UpstreamChoice::parse("bench"))->summary_path,
            good);
  // Named by its path it is what the person asked for: found (the run built on it is
  // then suspect: cli test ex05 --from, lab/upstream_input.cpp).
  EXPECT_EQ(find_upstream_result(root.path(), "ex01_reducer_efficiency", UpstreamChoice::parse(failed.string()))
                ->summary_path,
            failed);
}

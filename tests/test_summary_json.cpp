#include "dofbox/results/summary_json.hpp"
#include "dofbox/base/version.hpp"

#include <limits>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "results_test_support.hpp"

using dofbox::Error;
using dofbox::RunStatus;
using dofbox::Summary;
using dofbox::test::TempDir;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

Summary sample() {
  Summary s;
  s.exercise = "ex01_reducer_efficiency";
  s.set_result("efficiency", 0.62, "");
  s.set_result("friction_torque", 0.012, "Nm");
  s.set_result("efficiency_per_load", std::vector<double>{0.5, 0.6, 0.65}, "");
  s.set_result("undefined", std::numeric_limits<double>::quiet_NaN(), "s");
  s.parameters = {{"reduction", 192.0}, {"motor", "RE-max 17"}};
  s.columns = {{"load", "Nm"}, {"current", "A"}, {"efficiency", ""}};
  s.provenance.bench = "/dev/ttyUSB0";
  s.provenance.seed = 42;
  s.provenance.command_line = {"ex01_reducer_efficiency", "--port", "/dev/ttyUSB0"};
  s.provenance.status = RunStatus::interrupted;
  return s;
}

}  // namespace

TEST(Summary, AFailedRunSaysSoWithItsReason) {
  TempDir dir("summary-failed");
  dofbox::Summary s = sample();
  s.provenance.status = RunStatus::failed;
  s.provenance.status_reason = "end of input while asking for: distance moved forwards [cm]";
  dofbox::write_summary_json(dir / "summary.json", s);
  const nlohmann::json j = dofbox::read_summary_json(dir / "summary.json");
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["provenance"]["status"], "failed");
  EXPECT_EQ(j["provenance"]["status_reason"], "end of input while asking for: distance moved forwards [cm]");
  // A complete run has no reason to give.
  s.provenance.status = RunStatus::complete;
  s.provenance.status_reason.clear();
  dofbox::write_summary_json(dir / "summary.json", s);
  EXPECT_FALSE(dofbox::read_summary_json(dir / "summary.json")["provenance"].contains("status_reason"));
}

TEST(Summary, HoldsResultsWithUnitsParametersColumnsAndProvenance) {
  TempDir dir("summary");
  dofbox::write_summary_json(dir / "summary.json", sample());
  nlohmann::json j = dofbox::read_summary_json(dir / "summary.json");

  EXPECT_EQ(j["exercise"], "ex01_reducer_efficiency");
  EXPECT_EQ(j["results"]["efficiency"], (nlohmann::json{{"value", 0.62}, {"unit", ""}}));
  EXPECT_EQ(j["results"]["friction_torque"]["unit"], "Nm");
  EXPECT_EQ(j["results"]["efficiency_per_load"]["value"], (nlohmann::json{0.5, 0.6, 0.65}));
  EXPECT_TRUE(j["results"]["undefined"]["value"].is_null());
  EXPECT_EQ(j["parameters"]["reduction"], 192.0);
  EXPECT_EQ(j["parameters"]["motor"], "RE-max 17");
  EXPECT_EQ(j["columns"][0], (nlohmann::json{{"name", "load_Nm"}, {"quantity", "load"},
                                              {"unit", "Nm"}}));
  EXPECT_EQ(j["columns"][2]["name"], "efficiency");

  const auto& p = j["provenance"];
  EXPECT_EQ(p["toolkit"], "dofbox");
  EXPECT_EQ(p["version"], DOFBOX_VERSION);
  EXPECT_EQ(p["bench"], "/dev/ttyUSB0");
  EXPECT_EQ(p["seed"], 42);
  EXPECT_EQ(p["status"], "interrupted");
  EXPECT_EQ(p["command_line"][1], "--port");
  EXPECT_TRUE(std::regex_match(p["date"].get<std::string>(),
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << p["date"];
}

TEST(Summary, AbsentSeedIsNullAndGivenDateIsKept) {
  TempDir dir("summary");
  Summary s;
  s.exercise = "ex06_dynamics";
  s.provenance.date_utc = "2025-03-01T12:00:00Z";
  dofbox::write_summary_json(dir / "summary.json", s);
  nlohmann::json j = dofbox::read_summary_json(dir / "summary.json");
  EXPECT_TRUE(j["provenance"]["seed"].is_null());
  EXPECT_EQ(j["provenance"]["date"], "2025-03-01T12:00:00Z");
  EXPECT_EQ(j["provenance"]["bench"], "simulated");
  EXPECT_EQ(j["provenance"]["status"], "complete");
  EXPECT_TRUE(j["results"].is_object());
  EXPECT_TRUE(j["parameters"].is_object());
}

TEST(Summary, AProgramOfOnesOwnIsNamedInTheProvenanceAndTheToolkitsAreNot) {
  TempDir dir("summary");
  Summary s;
  s.exercise = "ex09_gait_control";
  dofbox::write_summary_json(dir / "toolkit.json", s);
  EXPECT_FALSE(dofbox::read_summary_json(dir / "toolkit.json")["provenance"].contains("program"));
  s.provenance.program = "student_gait";
  dofbox::write_summary_json(dir / "own.json", s);
  EXPECT_EQ(dofbox::read_summary_json(dir / "own.json")["provenance"]["program"], "student_gait");
}

TEST(Summary, RejectsResultNamesNoReaderAccepts) {
  Summary s;
  EXPECT_THAT(error_of([&] { s.set_result("gain margin", 1.0, "dB"); }),
              HasSubstr("result 'gain margin' is not a valid name"));
}

TEST(Summary, AFailedWriteLeavesTheEarlierSummaryIntact) {
  TempDir dir("summary");
  const auto path = dir / "summary.json";
  dofbox::write_summary_json(path, sample());
  const std::string before = dofbox::test::read_text(path);

  Summary huge = sample();
  for (int i = 0; i < 20000; ++i) huge.parameters.emplace(fmt::format("p{}", i), i * 1.5);
  std::string message;
  {
    dofbox::test::FileSizeLimit limit(16 * 1024);
    ASSERT_TRUE(limit.ok());
    message = error_of([&] { dofbox::write_summary_json(path, huge); });
  }
  EXPECT_THAT(message, HasSubstr(fmt::format("cannot write '{}'", path.string())));
  EXPECT_THAT(message, HasSubstr("File too large"));
  EXPECT_TRUE(dofbox::test::read_text(path) == before) << "summary.json was changed";
  EXPECT_THAT(dofbox::test::files_starting_with(dir.path(), ".summary.json"), IsEmpty());
}

TEST(Summary, MissingDirectoryThrowsNamingThePath) {
  TempDir dir("summary");
  auto path = dir / "nowhere" / "summary.json";
  EXPECT_THAT(error_of([&] { dofbox::write_summary_json(path, sample()); }),
              HasSubstr(fmt::format("cannot write '{}'", path.string())));
  EXPECT_THAT(error_of([&] { dofbox::read_summary_json(path); }), HasSubstr("cannot read"));
}

TEST(Summary, InvalidJsonIsReportedWithThePath) {
  TempDir dir("summary");
  std::ofstream(dir / "summary.json") << "{ not json";
  EXPECT_THAT(error_of([&] { dofbox::read_summary_json(dir / "summary.json"); }),
              HasSubstr("is not valid JSON"));
}

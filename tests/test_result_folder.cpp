#include "dofbox/results/result_folder.hpp"

#include <chrono>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/results/summary_json.hpp"
#include "results_test_support.hpp"

using dofbox::Error;
using dofbox::ResultFolder;
using dofbox::test::TempDir;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// 2025-03-01T12:00:00Z
const std::chrono::system_clock::time_point kNoon{std::chrono::seconds{1740830400}};

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(ResultFolder, SimulatedRunsWriteTheExerciseFolderDirectly) {
  TempDir root("results");
  ResultFolder folder(root.path(), "ex01_reducer_efficiency", true);
  EXPECT_EQ(folder.directory(), root / "ex01_reducer_efficiency");
  EXPECT_EQ(folder.exercise_directory(), folder.directory());
  EXPECT_EQ(folder.csv_path(), root / "ex01_reducer_efficiency/data.csv");
  EXPECT_EQ(folder.mat_path(), root / "ex01_reducer_efficiency/data.mat");
  EXPECT_EQ(folder.summary_path(), root / "ex01_reducer_efficiency/summary.json");
  EXPECT_TRUE(fs::is_directory(folder.figures_directory()));
  EXPECT_TRUE(folder.simulated());
}

TEST(ResultFolder, ASimulatedRegenerationReplacesOnlyTheSimulatedRun) {
  TempDir root("results");
  ResultFolder bench(root.path(), "ex06_dynamics", false, kNoon);
  write(bench.csv_path(), "bench data");
  ResultFolder first(root.path(), "ex06_dynamics", true);
  write(first.csv_path(), "old");
  write(first.mat_path(), "old");
  write(first.figures_directory() / "stale.png", "old");
  dofbox::Summary s;
  s.exercise = "ex06_dynamics";
  dofbox::write_summary_json(first.summary_path(), s);

  ResultFolder second(root.path(), "ex06_dynamics", true);
  EXPECT_FALSE(fs::exists(second.csv_path()));
  EXPECT_FALSE(fs::exists(second.mat_path()));
  EXPECT_FALSE(fs::exists(second.summary_path()));
  EXPECT_FALSE(fs::exists(second.figures_directory() / "stale.png"));
  EXPECT_TRUE(fs::is_directory(second.figures_directory()));
  // The bench run and `latest` are untouched.
  EXPECT_EQ(dofbox::test::read_text(bench.csv_path()), "bench data");
  EXPECT_EQ(fs::canonical(root / "ex06_dynamics/latest"), fs::canonical(bench.directory()));
}

TEST(ResultFolder, BenchRunsNeverOverwriteAndLatestPointsAtTheNewest) {
  TempDir root("results");
  ResultFolder first(root.path(), "ex01_reducer_efficiency", false, kNoon);
  EXPECT_EQ(first.directory(), root / "ex01_reducer_efficiency/runs/20250301T120000Z");
  write(first.csv_path(), "first measurement");

  // Same second: a suffix, never the same folder.
  ResultFolder second(root.path(), "ex01_reducer_efficiency", false, kNoon);
  EXPECT_EQ(second.directory(), root / "ex01_reducer_efficiency/runs/20250301T120000Z-2");
  write(second.csv_path(), "second measurement");
  fs::path latest = root / "ex01_reducer_efficiency/latest";
  ASSERT_TRUE(fs::is_symlink(latest));
  EXPECT_EQ(fs::read_symlink(latest), fs::path("runs/20250301T120000Z-2"));  // relative

  ResultFolder third(root.path(), "ex01_reducer_efficiency", false, kNoon + std::chrono::hours(1));
  EXPECT_EQ(third.directory().filename(), "20250301T130000Z");
  EXPECT_EQ(fs::canonical(latest), fs::canonical(third.directory()));
  EXPECT_TRUE(fs::is_directory(latest / "figures"));

  EXPECT_EQ(dofbox::test::read_text(first.csv_path()), "first measurement");
  EXPECT_EQ(dofbox::test::read_text(second.csv_path()), "second measurement");
  int runs = 0;
  for ([[maybe_unused]] const auto& entry :
       fs::directory_iterator(root / "ex01_reducer_efficiency/runs")) {
    ++runs;
  }
  EXPECT_EQ(runs, 3);
  EXPECT_TRUE(dofbox::test::files_starting_with(root / "ex01_reducer_efficiency", ".latest")
                  .empty());
}

TEST(ResultFolder, BenchRunsUseTheRealClockByDefault) {
  TempDir root("results");
  ResultFolder a(root.path(), "ex02_motor", false);
  ResultFolder b(root.path(), "ex02_motor", false);
  EXPECT_NE(a.directory(), b.directory());
  EXPECT_EQ(fs::canonical(root / "ex02_motor/latest"), fs::canonical(b.directory()));
  EXPECT_FALSE(b.simulated());
}

TEST(ResultFolder, ASimulatedRunRefusesToReplaceABenchSummary) {
  TempDir root("results");
  fs::create_directories(root / "ex01_reducer_efficiency");
  dofbox::Summary s;
  s.exercise = "ex01_reducer_efficiency";
  s.provenance.bench = "/dev/ttyUSB0";
  dofbox::write_summary_json(root / "ex01_reducer_efficiency/summary.json", s);
  write(root / "ex01_reducer_efficiency/data.csv", "precious");
  EXPECT_THAT(error_of([&] { ResultFolder f(root.path(), "ex01_reducer_efficiency", true); }),
              HasSubstr("holds a bench measurement (bench '/dev/ttyUSB0')"));
  EXPECT_EQ(dofbox::test::read_text(root / "ex01_reducer_efficiency/data.csv"), "precious");
}

TEST(ResultFolder, RejectsExerciseNamesOutsideTheLayout) {
  TempDir root("results");
  for (const char* bad : {"ex1_short", "ex01", "Ex01_upper", "ex01_../escape", "ex01_a b", ""}) {
    EXPECT_THAT(error_of([&] { ResultFolder f(root.path(), bad, true); }),
                HasSubstr("does not match exNN_name"))
        << bad;
  }
  EXPECT_TRUE(dofbox::is_valid_exercise_name("ex11_locomotion"));
}

TEST(ResultFolder, UncreatableRootNamesThePath) {
  TempDir root("results");
  write(root / "file", "x");
  EXPECT_THAT(error_of([&] { ResultFolder f(root / "file", "ex01_a", true); }),
              HasSubstr(fmt::format("cannot create results folder '{}'",
                                    (root / "file/ex01_a").string())));
}

TEST(ResultFolder, DefaultRootIsTheRepositoryResultsFolder) {
  const char* env = std::getenv("DOFBOX_RESULTS_DIR");
  fs::path expected = (env != nullptr && *env != '\0') ? fs::path(env)
                                                        : fs::path(DOFBOX_SOURCE_DIR) / "results";
  EXPECT_EQ(ResultFolder::default_root(), expected);
}

TEST(ResultFolder, AProgramOfOnesOwnHasItsOwnPlaceWithTheSameRules) {
  TempDir root("results");
  ResultFolder toolkit(root.path(), "ex09_gait_control", true);
  write(toolkit.csv_path(), "the toolkit's run");
  ResultFolder own(root.path(), "ex09_gait_control", "my_gait", true);
  EXPECT_EQ(own.directory(), root / "ex09_gait_control/programs/my_gait");
  EXPECT_EQ(own.program(), "my_gait");
  write(own.csv_path(), "mine");
  ResultFolder own_bench(root.path(), "ex09_gait_control", "my_gait", false, kNoon);
  EXPECT_EQ(own_bench.directory(), root / "ex09_gait_control/programs/my_gait/runs/20250301T120000Z");
  EXPECT_EQ(fs::read_symlink(root / "ex09_gait_control/programs/my_gait/latest"), fs::path("runs/20250301T120000Z"));
  // A regeneration of the toolkit's ex09 leaves the program's runs alone, and the
  // program's simulated run leaves the toolkit's.
  ResultFolder again(root.path(), "ex09_gait_control", true);
  EXPECT_TRUE(fs::exists(own.csv_path()));
  EXPECT_TRUE(fs::is_directory(own_bench.directory()));
  EXPECT_FALSE(fs::exists(root / "ex09_gait_control/latest"));
  EXPECT_THAT(error_of([&] { ResultFolder(root.path(), "ex09_gait_control", "a/b", true); }),
              HasSubstr("program name 'a/b' is not a folder name"));
  EXPECT_THAT(error_of([&] { ResultFolder(root.path(), "ex09_gait_control", "", true); }),
              HasSubstr("program name '' is not a folder name"));
}

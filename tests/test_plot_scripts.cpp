// The plot-script pipeline end to end: a fake exercise ex00_example (a sampled sine)
// is written by the library, then scripts/plot_example.py and
// scripts/octave/plot_example.m render its figures, which must be real PNGs. Then every
// exercise's scripts on an INTERRUPTED run: each exercise run for real (--quick), its
// first half of data.csv rewritten by the library's ResultWriter left unfinished (as a
// Ctrl-C leaves it: status interrupted, no results, no extra data.mat variables).
// The folders are kept under <build>/test-results/ for inspection.
#include <cmath>
#include <cstdint>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dofbox/results/result_writer.hpp"
#include "dofbox/results/summary_json.hpp"
#include "results_test_support.hpp"

using dofbox::test::CommandResult;
using dofbox::test::shell_quote;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

namespace {

/// Writes the fake ex00_example simulated run under `root`; returns its folder.
fs::path write_example(const fs::path& root) {
  dofbox::ResultFolder folder(root, "ex00_example", true);
  dofbox::Provenance provenance;
  provenance.seed = 42;
  provenance.command_line = {"dofbox_tests", "--gtest_filter=ResultFolderPlots.*"};
  const double amplitude_rad = 0.5;
  const double frequency_Hz = 2.0;
  dofbox::ResultWriter out(folder, {{"time", "s"}, {"position", "rad"}, {"current", "A"}},
                           {{"frequency_Hz", frequency_Hz}, {"amplitude_rad", amplitude_rad},
                            {"model", "fake sine"}},
                           provenance);
  double peak = 0.0;
  for (int i = 0; i <= 200; ++i) {
    double t = i * 0.005;
    double position = amplitude_rad * std::sin(2 * M_PI * frequency_Hz * t);
    peak = std::max(peak, std::abs(position));
    out.append({t, position, 0.2 * std::cos(2 * M_PI * frequency_Hz * t)});
  }
  out.set_result("amplitude", peak, "rad");
  out.finish(dofbox::RunStatus::complete);
  return folder.directory();
}

fs::path example_root(const std::string& kind) {
  return fs::path(DOFBOX_BIN_DIR) / ".." / "test-results" / kind;
}

struct PngInfo {
  bool signature_ok{false};
  std::uint32_t width{};
  std::uint32_t height{};
  std::uintmax_t bytes{};
};

PngInfo png_info(const fs::path& path) {
  PngInfo info;
  std::string data = dofbox::test::read_text(path);
  info.bytes = data.size();
  const std::string signature = "\x89PNG\r\n\x1a\n";
  info.signature_ok = data.size() > 24 && data.compare(0, 8, signature) == 0 &&
                      data.compare(12, 4, "IHDR") == 0;
  if (info.signature_ok) {
    auto be32 = [&](std::size_t at) {
      return (std::uint32_t(std::uint8_t(data[at])) << 24) |
             (std::uint32_t(std::uint8_t(data[at + 1])) << 16) |
             (std::uint32_t(std::uint8_t(data[at + 2])) << 8) | std::uint32_t(std::uint8_t(data[at + 3]));
    };
    info.width = be32(16);
    info.height = be32(20);
  }
  return info;
}

void expect_plausible_png(const fs::path& path) {
  ASSERT_TRUE(fs::exists(path)) << path;
  PngInfo png = png_info(path);
  EXPECT_TRUE(png.signature_ok) << path << " is not a PNG";
  EXPECT_GT(png.bytes, 10'000u) << path << " is too small to hold two labelled plots";
  EXPECT_LT(png.bytes, 5'000'000u) << path;
  EXPECT_GE(png.width, 400u) << path;
  EXPECT_GE(png.height, 300u) << path;
  EXPECT_LE(png.width, 4000u) << path;
}

}  // namespace

TEST(ResultFolderPlots, PythonInterpreterWithMatplotlibIsFound) {
  std::string why;
  std::string python = dofbox::test::python_with_matplotlib(&why);
  ASSERT_FALSE(python.empty()) << why;
  CommandResult r = dofbox::test::run_command(
      shell_quote(python) + " -c 'import matplotlib, numpy, scipy; print(\"ok\")'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(ResultFolderPlots, PythonExampleRendersALabelledPng) {
  std::string why;
  std::string python = dofbox::test::python_with_matplotlib(&why);
  ASSERT_FALSE(python.empty()) << why;
  fs::path folder = write_example(example_root("python"));
  CommandResult r = dofbox::test::run_command(
      shell_quote(python) + " " +
      shell_quote((dofbox::test::source_dir() / "scripts/plot_example.py").string()) + " " +
      shell_quote(folder.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("wrote "));
  expect_plausible_png(folder / "figures/position.png");
}

TEST(ResultFolderPlots, OctaveExampleRendersALabelledPng) {
  ASSERT_FALSE(dofbox::test::octave_path().empty()) << dofbox::test::kOctaveMissing;
  fs::path folder = write_example(example_root("octave"));
  std::string code = fmt::format(
      "addpath('{}'); plot_example('{}')",
      (dofbox::test::source_dir() / "scripts/octave").string(), folder.string());
  CommandResult r = dofbox::test::run_octave(code);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("wrote "));
  // Its own file name: the Python script's position.png is not overwritten.
  expect_plausible_png(folder / "figures/position_octave.png");
}

TEST(ResultFolderPlots, PlotScriptsFollowLatestForBenchRuns) {
  std::string why;
  std::string python = dofbox::test::python_with_matplotlib(&why);
  ASSERT_FALSE(python.empty()) << why;
  dofbox::test::TempDir root("plots");
  {
    dofbox::ResultFolder bench(root.path(), "ex00_example", false);
    dofbox::Provenance provenance;
    provenance.bench = "/dev/ttyUSB0";
    dofbox::ResultWriter out(bench, {{"time", "s"}, {"position", "rad"}, {"current", "A"}},
                             {{"frequency_Hz", 1.0}}, provenance);
    for (int i = 0; i < 50; ++i) out.append({i * 0.01, std::sin(i * 0.1), 0.0});
    out.set_result("amplitude", 1.0, "rad");
    out.finish(dofbox::RunStatus::complete);
  }
  CommandResult r = dofbox::test::run_command(
      shell_quote(python) + " " +
      shell_quote((dofbox::test::source_dir() / "scripts/plot_example.py").string()) + " " +
      shell_quote((root / "ex00_example").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_plausible_png(root / "ex00_example/latest/figures/position.png");
}

namespace {

struct ExercisePlots {
  std::string exercise;
  std::string python;  // scripts/<python>.py, "" = another engineer's / none
  std::string octave;  // scripts/octave/<octave>.m
  std::vector<std::string> args;
};

const std::vector<ExercisePlots>& exercise_plots() {
  static const std::vector<ExercisePlots> all = {
      {"ex01_reducer_efficiency", "plot_ex01", "plot_torque_data", {}},
      {"ex02_backlash", "plot_ex02", "plot_backlash", {}},
      {"ex03_resolution", "plot_ex03", "plot_resolution", {}},
      {"ex04_transfer_function", "plot_ex04", "plot_bode", {}},
      {"ex05_pd_design", "plot_ex05", "plot_pd_design", {}},
      {"ex06_step_response", "plot_ex06", "plot_step", {}},
      {"ex07_robot_design", "", "plot_robot_design", {}},
      // Robot runs without their video: it costs about a wall second per simulated second
      // and is tested on its own (tests/cli/video_and_photos.sh).
      {"ex08_joint_trajectory", "", "plot_joint_trajectory", {"--no-video"}},
      {"ex09_gait_control", "plot_ex09", "plot_gait_control", {"--no-video", "--run", "forward:1,stop:0.3,backward:1"}},
      {"ex10_robot_speed", "plot_ex10", "plot_robot_speed", {"--no-video"}},
      {"ex11_max_mass", "", "plot_max_mass", {"--no-video"}},
  };
  return all;
}

dofbox::ParameterSet parameters_of(const nlohmann::json& summary) {
  dofbox::ParameterSet p;
  for (const auto& [name, value] : summary["parameters"].items()) {
    if (value.is_number()) p.emplace(name, value.get<double>());
    else if (value.is_string()) p.emplace(name, value.get<std::string>());
    else p.emplace(name, NAN);  // null: a non-finite number
  }
  return p;
}

/// The interrupted copy of the complete run `complete` under `root`: the library's
/// ResultWriter, given the run's columns, parameters and first half of its rows, is
/// destroyed unfinished. Returns its folder.
fs::path write_interrupted_copy(const fs::path& complete, const fs::path& root, const std::string& exercise) {
  const nlohmann::json summary = dofbox::read_summary_json(complete / "summary.json");
  std::vector<dofbox::CsvColumn> columns;
  for (const auto& c : summary["columns"]) {
    columns.push_back({c["quantity"].get<std::string>(), c["unit"].get<std::string>()});
  }
  dofbox::Provenance provenance;
  provenance.seed = 1;
  provenance.command_line = {exercise, "(interrupted copy made by dofbox_tests)"};
  dofbox::ResultFolder folder(root, exercise, true);
  {
    dofbox::ResultWriter out(folder, columns, parameters_of(summary), provenance);
    const auto lines = dofbox::test::read_lines(complete / "data.csv");
    const std::size_t rows = lines.size() > 1 ? (lines.size() - 1 + 1) / 2 : 0;
    std::vector<double> row;
    for (std::size_t i = 1; i <= rows; ++i) {
      row.clear();
      for (const std::string& cell : dofbox::test::split(lines[i], ',')) row.push_back(std::stod(cell));
      out.append(row);
    }
  }  // unfinished: data.mat and summary.json "interrupted"
  return folder.directory();
}

}  // namespace

TEST(ResultFolderPlots, EveryPlotScriptDrawsAnInterruptedRunMarkedAsSuch) {
  std::string why;
  const std::string python = dofbox::test::python_with_matplotlib(&why);
  ASSERT_FALSE(python.empty()) << why;
  const bool octave = !dofbox::test::octave_path().empty();
  const fs::path complete_root = example_root("complete");
  const fs::path interrupted_root = example_root("interrupted");
  fs::remove_all(complete_root);
  fs::remove_all(interrupted_root);
  const fs::path bin = DOFBOX_BIN_DIR;
  for (const ExercisePlots& e : exercise_plots()) {
    std::string command = shell_quote((bin / e.exercise).string()) + " --quick --yes --out " +
                          shell_quote(complete_root.string());
    for (const std::string& a : e.args) command += " " + shell_quote(a);
    CommandResult run = dofbox::test::run_command(command + " </dev/null");
    ASSERT_EQ(run.exit_code, 0) << command << "\n" << run.output;
    // The program ends by printing the commands that draw its figures (then the result line).
    std::vector<std::string> printed;
    bool in_figures = false;
    for (const std::string& line : dofbox::test::split(run.output, '\n')) {
      if (line == "figures:") in_figures = true;
      else if (in_figures && line.rfind("  ", 0) == 0) printed.push_back(line.substr(2));
      else in_figures = false;
    }
    ASSERT_EQ(printed.size(), 2u) << e.exercise << ":\n" << run.output;
    EXPECT_THAT(printed[0], HasSubstr("scripts/plot_ex" + e.exercise.substr(2, 2) + ".py " +
                                      (complete_root / e.exercise).lexically_normal().string()));
    EXPECT_THAT(printed[1], HasSubstr(e.octave + "('" + (complete_root / e.exercise).lexically_normal().string() + "')"));
    const fs::path folder = write_interrupted_copy(complete_root / e.exercise, interrupted_root, e.exercise);
    const auto summary = dofbox::read_summary_json(folder / "summary.json");
    ASSERT_EQ(summary["status"], "interrupted") << folder;
    ASSERT_TRUE(summary["results"].empty()) << folder;

    if (!e.python.empty()) {
      CommandResult p = dofbox::test::run_command("bash -c " + shell_quote(printed[0]) + " </dev/null");
      EXPECT_EQ(p.exit_code, 0) << printed[0] << ":\n" << p.output;
      EXPECT_THAT(p.output, HasSubstr("wrote ")) << printed[0] << ":\n" << p.output;
      CommandResult r = dofbox::test::run_command(
          shell_quote(python) + " " +
          shell_quote((dofbox::test::source_dir() / "scripts" / (e.python + ".py")).string()) + " " +
          shell_quote(folder.string()));
      EXPECT_EQ(r.exit_code, 0) << e.python << ":\n" << r.output;
      EXPECT_THAT(r.output, Not(HasSubstr("Traceback"))) << e.python;
      EXPECT_THAT(r.output, HasSubstr("marked on every figure: INTERRUPTED")) << e.python << ":\n" << r.output;
      EXPECT_THAT(r.output, HasSubstr("wrote ")) << e.python << ":\n" << r.output;
    }
    if (octave) {
      CommandResult r = dofbox::test::run_octave(fmt::format(
          "addpath('{}'); {}('{}')", (dofbox::test::source_dir() / "scripts/octave").string(), e.octave,
          folder.string()));
      EXPECT_EQ(r.exit_code, 0) << e.octave << ":\n" << r.output;
      EXPECT_THAT(r.output, Not(HasSubstr("called from"))) << e.octave << ": a traceback\n" << r.output;
      EXPECT_THAT(r.output, HasSubstr("marked on every figure: INTERRUPTED")) << e.octave << ":\n" << r.output;
      EXPECT_THAT(r.output, HasSubstr("_octave.png")) << e.octave << ":\n" << r.output;
      // And on the complete run, by the very command the exercise printed: every figure
      // drawn, none overwriting a Python one.
      CommandResult c = dofbox::test::run_command("bash -c " + shell_quote(printed[1]) + " </dev/null");
      EXPECT_EQ(c.exit_code, 0) << printed[1] << ":\n" << c.output;
      EXPECT_THAT(c.output, HasSubstr("_octave.png")) << printed[1] << ":\n" << c.output;
      EXPECT_THAT(c.output, Not(HasSubstr("not drawn"))) << printed[1] << ":\n" << c.output;
    }
  }
  for (const auto& entry : fs::recursive_directory_iterator(interrupted_root)) {
    if (entry.path().extension() == ".png") expect_plausible_png(entry.path());
  }
  if (!octave) {
    if (dofbox::test::under_ci()) FAIL() << dofbox::test::kOctaveMissing;
    GTEST_SKIP() << dofbox::test::kOctaveMissing;
  }
}

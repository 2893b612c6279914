// A program of one's own records its walk as ex09 does: on the simulated robot behind a
// pseudo-terminal, GaitRunRecord writes ex09_gait_control/programs/<program>/ with
// data.csv rows from the cycles, summary.json naming the program, its robot and gait
// files, the displacement and bus cycles and the direction checks; the toolkit's own
// ex09 folder is not touched; a record left unfinished keeps its rows as interrupted;
// a program name that is no folder name is refused.
#include "dofbox/lab/gait_run_record.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/lab/bench_connection.hpp"
#include "dofbox/results/summary_json.hpp"
#include "dofbox/robot/robot_description.hpp"

using namespace dofbox;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

struct OwnProgram {
  OwnProgram()
      : root(fs::temp_directory_path() / ("gait_run_record_" + std::to_string(::getpid()))),
        bench(options()),
        robot(load_robot_description(robot_file("inchworm"))),
        gait(load_gait(gait_file("inchworm_wave"), robot)) {
    for (const RobotModule& m : robot.modules) joints.push_back(static_cast<std::uint8_t>(m.i2c_address));
  }
  ~OwnProgram() { fs::remove_all(root); }
  static BenchOptions options() {
    BenchOptions o;
    o.robot = robot_file("inchworm").string();
    return o;
  }
  GaitRunRecordOptions record_options() const {
    return {.program = "my_gait",
            .command_line = {"my_gait", "--plan", "forward:0.5"},
            .results_root = root,
            .robot_file = robot_file("inchworm"),
            .gait_file = gait_file("inchworm_wave"),
            .plan = "forward:0.5",
            .video = false};
  }
  fs::path root;
  BenchConnection bench;
  RobotDescription robot;
  Gait gait;
  std::vector<std::uint8_t> joints;
};

std::size_t data_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines - 1;  // the header
}

}  // namespace

TEST(GaitRunRecord, WritesExerciseNinesRecordUnderTheProgramsName) {
  OwnProgram p;
  std::ostringstream out;
  fs::path folder;
  {
    GaitRunRecord record(p.bench, p.record_options(), p.gait, out);
    folder = record.folder().directory();
    GaitStreamer streamer(p.bench.bus(), p.bench.clock(), p.joints, p.gait);
    record.attach(streamer);
    streamer.program_joints();
    const auto plan = parse_gait_plan("forward:0.5,backward:0.5", p.gait.period_s);
    streamer.run(plan, record.cycle_callback(), [&](const GaitSegmentReport& s) { record.on_segment(s); });
    record.finish();
    EXPECT_THROW(record.finish(), Error);
  }
  EXPECT_EQ(folder, p.root / "ex09_gait_control" / "programs" / "my_gait");
  EXPECT_FALSE(fs::exists(p.root / "ex09_gait_control" / "summary.json"));  // the toolkit's place stays free
  // 2 x 0.5 periods of 4.31 s at one row per 20 ms: about 215 rows.
  EXPECT_GT(data_rows(folder / "data.csv"), 150u);
  const nlohmann::json s = read_summary_json(folder / "summary.json");
  EXPECT_EQ(s["exercise"], "ex09_gait_control");
  EXPECT_EQ(s["provenance"]["program"], "my_gait");
  EXPECT_EQ(s["provenance"]["bench"], "simulated");
  EXPECT_EQ(s["provenance"]["command_line"][0], "my_gait");
  EXPECT_EQ(s["parameters"]["robot"], robot_file("inchworm").lexically_normal().string());
  EXPECT_EQ(s["parameters"]["gait_file"], gait_file("inchworm_wave").lexically_normal().string());
  EXPECT_EQ(s["parameters"]["video"], "skipped: --no-video");
  EXPECT_GT(s["results"]["bus_cycles"]["value"].get<double>(), 100.0);
  EXPECT_TRUE(std::isfinite(s["results"]["displacement"]["value"].get<double>()));
  ASSERT_EQ(s["checks"].size(), 2u);  // forwards went forwards, backwards backwards
  EXPECT_EQ(s["status"], "ok") << s.dump();
  EXPECT_THAT(out.str(), HasSubstr("results: " + folder.string()));
}

TEST(GaitRunRecord, AnUnfinishedRecordKeepsItsRowsAsInterrupted) {
  OwnProgram p;
  std::ostringstream out;
  fs::path folder;
  {
    GaitRunRecord record(p.bench, p.record_options(), p.gait, out);
    folder = record.folder().directory();
    GaitStreamer streamer(p.bench.bus(), p.bench.clock(), p.joints, p.gait);
    record.attach(streamer);
    streamer.program_joints();
    streamer.run({GaitCommand::stop, 0.2}, record.cycle_callback());
  }  // no finish(): a program that threw
  EXPECT_GT(data_rows(folder / "data.csv"), 5u);
  const nlohmann::json s = read_summary_json(folder / "summary.json");
  EXPECT_EQ(s["provenance"]["status"], "interrupted");
}

TEST(GaitRunRecord, RefusesAProgramNameThatIsNoFolderName) {
  OwnProgram p;
  std::ostringstream out;
  GaitRunRecordOptions o = p.record_options();
  o.program = "../elsewhere";
  try {
    GaitRunRecord record(p.bench, o, p.gait, out);
    FAIL() << "accepted " << o.program;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("program name '../elsewhere' is not a folder name"));
  }
}

#pragma once
// The result folder of a program of one's own that walks the robot (handout exercise 9,
// "graded on the code and on the video"): the same record as ex09_gait_control's, so
// that scripts/report.sh shows the student's run in exercise 9's section and
// `report.sh --hand-in` finds the robot and gait it used.
//
//   RESULTS/ex09_gait_control/programs/<program>/     simulated robot (replaced each run)
//       data.csv  data.mat  summary.json               (GaitRunLog: time, command, ...,
//       video.mp4  figures/frames.png                   displacement, bus_cycles)
//       runs/<UTC stamp>/                              at a bench (never replaced; no video:
//                                                      film the robot, report.sh --video)
//
// summary.json's provenance names the program ("program") and its command line; the
// parameters name the robot and gait files. The call, around GaitStreamer:
//
//   dofbox::GaitRunRecord record(bench, {.program = "my_gait", .command_line = {argv, argv + argc},
//                                        .robot_file = robot_path, .gait_file = gait_path, .plan = plan},
//                                gait, std::cout);
//   record.attach(streamer);                                   // the video's overlay
//   streamer.run(plan, record.cycle_callback(), [&](auto& s) { record.on_segment(s); });
//   record.finish();                                           // summary.json, video.mp4
//
// If finish() is not reached (an exception, Ctrl-C), what was logged is kept with the
// status "interrupted" and the video so far is still written.
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "dofbox/lab/bench_connection.hpp"
#include "dofbox/lab/gait_run_log.hpp"
#include "dofbox/lab/gait_streaming.hpp"
#include "dofbox/results/result_folder.hpp"
#include "dofbox/results/result_writer.hpp"
#include "dofbox/robot/robot_gait.hpp"

namespace dofbox {

class ExerciseVideo;

struct GaitRunRecordOptions {
  std::string program;                    ///< the program's name: its folder and provenance.program
  std::vector<std::string> command_line;  ///< argv, for the provenance
  std::filesystem::path results_root;     ///< empty: default_results_root() (DOFBOX_RESULTS_DIR, ./results)
  std::filesystem::path robot_file;       ///< the robot design the run used (parameter "robot")
  std::filesystem::path gait_file;        ///< the gait file the run used (parameter "gait_file")
  std::string plan;                       ///< the plan, or "" for the keyboard (parameter "plan")
  bool video{true};                       ///< video.mp4 of the simulated robot
  std::uint64_t seed{1};                  ///< the simulated bench's seed, for the provenance
};

class GaitRunRecord {
 public:
  /// Opens the result folder and data.csv, and on the simulated robot starts the video.
  /// `bench` and `gait` must outlive the record. Throws Error (bad program name,
  /// unwritable folder).
  GaitRunRecord(BenchConnection& bench, GaitRunRecordOptions options, const Gait& gait, std::ostream& out);
  ~GaitRunRecord();
  GaitRunRecord(const GaitRunRecord&) = delete;
  GaitRunRecord& operator=(const GaitRunRecord&) = delete;

  /// Each segment's command goes to the video's overlay line "command".
  void attach(GaitStreamer& streamer);
  /// GaitStreamer::run's per-cycle callback: data.csv's rows.
  GaitCycleCallback cycle_callback();
  /// After each segment; returns the displacement since the start [m] (NaN at a bench).
  double on_segment(const GaitSegmentReport& segment);
  /// Writes the results (displacement, bus_cycles of `streamer`'s cycles given to
  /// attach(), the direction checks), data.mat and summary.json (status complete), then
  /// video.mp4 and figures/frames.png; prints where. Call once.
  void finish();

  const ResultFolder& folder() const { return folder_; }
  ResultWriter& results() { return writer_; }
  const GaitRunLog& log() const { return log_; }

 private:
  BenchConnection& bench_;
  std::ostream& out_;
  ResultFolder folder_;
  std::unique_ptr<ExerciseVideo> video_;  // before writer_: its status is a parameter
  ResultWriter writer_;
  GaitRunLog log_;
  GaitStreamer* streamer_{nullptr};
  bool finished_{false};
};

}  // namespace dofbox

#pragma once
// The one lifecycle of every exercise program (ex01-ex11): its command line, opening
// the bench it needs (a module bench, a robot, or none), the operator (a person or the
// simulated one), numbered instructions, a progress bar, the result folder, and the
// safe ending: on Ctrl-C, SIGTERM or an error (end of input at a prompt, a bus error)
// every motor is turned off and what was measured is kept (data.csv row by row;
// summary.json status "interrupted" or "failed", with the reason).
//
// At a bench (--port) the watchdog of every module the run drives is armed
// (kBenchWatchdogTimeout_s, bus/module_commands.hpp) and kept fed while the program
// lives: by the bus traffic of a measurement, by wait()'s reads, and at a prompt by a
// keep-alive thread (lab/keep_alive.hpp). A program killed at any point (kill -9)
// leaves every motor off one watchdog time later.
//
// Options, wherever they mean something:
//   every program      --out --seed --yes --quick --version --help (--yes and --quick
//                      accepted everywhere, listed where they change something: unlist())
//   at a bench         --port --dialect --force  (module and robot exercises)
//   one module         --address                 (module exercises)
//   a robot            --robot --gait (a shipped NAME or a FILE) --no-video --view
//                      [--view-screenshot --view-speed]
//                                                (robot exercises, bench or not)
// Exit codes: 0 done, 1 runtime failure (message on stderr), 2 bad command line,
// 130 Ctrl-C.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dofbox/lab/bench_connection.hpp"
#include "dofbox/lab/bench_operator.hpp"
#include "dofbox/lab/pose_sink.hpp"
#include "dofbox/results/result_folder.hpp"
#include "dofbox/results/result_writer.hpp"
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/robot/robot_gait.hpp"

namespace dofbox {

class RobotBench;
class SimulatedBench;
class RobotWorld;
class ExerciseVideo;
class ExerciseView;
class BenchPoses;

/// What an exercise runs on.
enum class ExerciseBench {
  module,       // one module of the kit (ex01-ex04, ex06): a bench, or the simulated one
  robot,        // the robot (ex09-ex11): its modules at a bench, or the simulated robot
  robot_model,  // the robot's design in simulation only (ex07, ex08): no bench
  desk,         // a computation from earlier results (ex05): no bench
};

struct ExerciseOptions {
  std::string port;                 // empty: the simulated bench / robot
  std::string dialect{"checked"};
  bool force_port{false};           // --force: use a port another program holds
  double timeout_ms{50.0};          // --timeout-ms: per transaction attempt at a bench
  std::string address;              // module under test ("0x10"); empty: the first found
  std::filesystem::path out;        // results root; empty: default_results_root()
  std::uint64_t seed{1};            // simulated bench: module i drawn with seed + i
  bool yes{false};                  // no "press Enter" prompts
  bool quick{false};                // fewer points, shorter runs (CI)
  std::filesystem::path robot;      // robot exercises: data/robots/*.toml
  std::filesystem::path gait;       // robot exercises: data/gaits/*.toml
  bool no_video{false};             // robot exercises: no video.mp4 / figures/frames.png
  bool view{false};                 // robot exercises: the live view window (issue 11)
  std::filesystem::path view_screenshot;  // the live view's last frame as PNG (implies view)
  double view_speed{1.0};           // simulated robot with the view: x real time shown, 0 = unpaced
};

/// The command line of an exercise; add the exercise's own options to app().
class ExerciseCli {
 public:
  ExerciseCli(std::string name, std::string title, ExerciseBench bench = ExerciseBench::module);
  CLI::App& app() { return app_; }
  ExerciseOptions& options() { return options_; }
  const ExerciseOptions& options() const { return options_; }
  ExerciseBench bench() const { return bench_; }
  const std::string& name() const { return name_; }
  const std::string& title() const { return title_; }
  /// Keeps `option` ("--no-video") accepted but leaves it out of --help: for a common
  /// option this program has nothing to change with (scripts pass --yes, --quick,
  /// --no-video to every program; ex05 asks nothing, ex07 makes no video).
  void unlist(const std::string& option);
  std::vector<std::string> command_line;  // filled by parse()

  /// Parses argv; returns an exit code to return now (0 after --help/--version, 2 with
  /// one line on stderr for a bad option) or nullopt.
  std::optional<int> parse(int argc, char** argv);

 private:
  std::string name_;
  std::string title_;
  ExerciseBench bench_;
  CLI::App app_;
  ExerciseOptions options_;
};

class Exercise {
 public:
  /// Opens what the exercise needs (the bench and the module under test, the robot and
  /// its modules, or nothing). Throws on failure.
  Exercise(const ExerciseCli& cli, std::ostream& out, std::istream& in);
  ~Exercise();
  Exercise(const Exercise&) = delete;
  Exercise& operator=(const Exercise&) = delete;

  const std::string& name() const { return name_; }
  const ExerciseOptions& options() const { return options_; }
  bool quick() const { return options_.quick; }
  std::ostream& out() { return out_; }

  /// Whether a bench (real or simulated) is open; bench(), bus(), clock() and
  /// bench_operator() throw Error when not.
  bool has_bench() const { return bench_ != nullptr; }
  BenchConnection& bench();
  ModuleBus& bus() { return bench().bus(); }
  /// The bench's clock; on the simulated robot with a paced live view, one whose waits
  /// also step the robot's physics (lab/src/robot_wait_clock.hpp), same times.
  Clock& clock();
  BenchOperator& bench_operator();
  /// Whether the results come from simulation (no --port).
  bool simulated() const { return options_.port.empty(); }

  /// Module exercises: I2C address of the module under test.
  std::uint8_t module() const { return module_; }
  /// The modules this run drives: those found (module exercises) or the robot's.
  const std::vector<std::uint8_t>& modules() const { return modules_; }

  /// Robot exercises: the design and the gait given by --robot / --gait (loaded once).
  const RobotDescription& robot();
  const Gait& gait();

  /// The simulated modules (ground truth, fixture actions), or nullptr.
  SimulatedBench* simulated_bench();
  /// The simulated robot behind the bus (ground truth), or nullptr.
  RobotBench* simulated_robot();

  /// Robot exercises, simulated (issue 11): video.mp4 of the run, the camera following
  /// the robot, the overlay showing simulated time, `command` ("forwards", "stop",
  /// "backwards"; ex11 adds the line "payload") and the distance moved. annotate()
  /// sets overlay line `key` from now on; no-op when there is no video (--no-video,
  /// no graphics, a real bench). annotator(): the same, for GaitStreamer's commands.
  void annotate(const std::string& text, const std::string& key = "command");
  std::function<void(std::string_view)> annotator();
  /// Films a world the exercise steps itself (ex08), continuing the run's video (and
  /// showing it in the live view with --view).
  void film(RobotWorld& world);
  /// At a real bench: where the bus cycles' joint angles go (GaitStreamer::set_pose_sink):
  /// the live view (--view, the commanded pose as a ghost) and the video made from the
  /// encoder readings after the run. nullptr in simulation (the simulated robot's
  /// physics steps feed both) and for exercises without a robot.
  PoseSink* pose_sink();
  /// summary.json's parameter "video": "video.mp4" or "skipped: <why>"; empty if none.
  std::string video_status() const;
  /// Ends the video: video.mp4 and figures/frames.png into the result folder (at a real
  /// bench rendered now from the kept encoder readings), and closes the live view
  /// (writing --view-screenshot). Called by run_exercise however the run ends (Ctrl-C
  /// included); idempotent.
  void finish_video() noexcept;
  /// Robot designs (ex07): figures/photo_iso.png, photo_side.png, photo_top.png
  /// (1280 x 720) of the model `mjcf` as generated (zero pose), rendered headless; the
  /// parameter "photos" in summary.json says "figures/photo_*.png" or "skipped: <why>".
  /// With --view the design in its zero pose stays in the window until the person
  /// closes it (without --yes). Call after open_results().
  void photograph(const std::string& mjcf);

  /// Prints "Step n: text" (the handout's protocol, numbered).
  void step(const std::string& text);
  /// Draws a progress bar on a terminal (nothing when output is not a terminal).
  void progress(std::size_t done, std::size_t total, const std::string& label);

  /// An earlier result this run uses (lab/upstream_input.hpp): written into the
  /// provenance's inputs by open_results() (and after it, into the open writer's).
  void record_input(ProvenanceInput input);

  /// Marks this run's results suspect for a reason that is no plausibility check of its
  /// own (an input that is an unfinished run, named by --from PATH): a failed check
  /// `name` with `reason` in summary.json, now or when the results are opened.
  void mark_suspect(std::string name, std::string reason);

  /// Ends the results (if open and not finished) as interrupted or failed with
  /// `reason`; errors are printed, not thrown. Called by run_exercise.
  void end_results(RunStatus status, const std::string& reason) noexcept;

  /// Opens the result folder and data.csv. Call once.
  ResultWriter& open_results(std::vector<CsvColumn> columns, ParameterSet parameters);
  bool has_results() const { return writer_ != nullptr; }
  /// Throw Error before open_results().
  ResultWriter& results();
  const ResultFolder& folder() const;

  /// Waits `duration_s` on the bench's clock (simulated time on the simulated bench),
  /// checking for Ctrl-C; reads the module under test every 50 ms meanwhile (a robot at a
  /// bench: each of its modules) so that a watchdog does not stop a motor in a long wait.
  void wait(double duration_s);

  /// Turns every motor this run drives off (best effort); no-op without a bench.
  void stop_motors() noexcept;

 private:
  std::string name_;
  std::string title_;
  ExerciseBench kind_;
  ExerciseOptions options_;
  std::vector<std::string> command_line_;
  std::ostream& out_;
  std::unique_ptr<BenchConnection> bench_;
  std::unique_ptr<BenchOperator> operator_;
  std::vector<std::uint8_t> modules_;
  std::uint8_t module_{};
  std::optional<RobotDescription> robot_;
  std::optional<Gait> gait_;
  int step_{0};
  std::unique_ptr<ResultFolder> folder_;
  std::unique_ptr<ResultWriter> writer_;
  std::unique_ptr<ExerciseView> view_;    // after bench_, before video_ and bench_poses_
  std::unique_ptr<Clock> wait_clock_;     // after bench_ (uses its clock and robot)
  std::unique_ptr<BenchPoses> bench_poses_;
  std::unique_ptr<ExerciseVideo> video_;  // after bench_ and view_: ends first
  ExerciseView* ensure_view();            // opens the view with --view; else nullptr
  std::vector<ProvenanceInput> inputs_;
  std::vector<std::pair<std::string, std::string>> suspect_marks_;  // name, reason
  bool tty_{false};
  /// At a bench: arms the watchdogs of modules_ and the prompt's keep-alive.
  void guard_motors();
};

/// The commands that draw the figures of `exercise`'s run in `run_folder`: the Python
/// script and the Octave function (scripts/plot_exNN.py, scripts/octave/); empty when
/// the toolkit's scripts/ is not beside its data. run_exercise prints them at the end.
std::vector<std::string> plot_commands(const std::string& exercise, const std::filesystem::path& run_folder);

/// Parses, opens the exercise and runs `body`; turns the motors off however it ends.
/// Exit codes: 0 done, 1 error (message on stderr), 2 bad command line, 130 Ctrl-C.
int run_exercise(ExerciseCli& cli, int argc, char** argv, const std::function<void(Exercise&)>& body);

}  // namespace dofbox

#include "dofbox/lab/gait_run_record.hpp"

#include <cmath>
#include <ostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/lab/exercise.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/sim_robot/robot_world.hpp"
#include "exercise_video.hpp"

namespace dofbox {
namespace {

constexpr const char* kExercise = "ex09_gait_control";

ResultFolder open_folder(BenchConnection& bench, const GaitRunRecordOptions& o) {
  const std::filesystem::path root = o.results_root.empty() ? ResultFolder::default_root() : o.results_root;
  return ResultFolder(root, kExercise, o.program, bench.simulated());
}

std::unique_ptr<ExerciseVideo> open_video(BenchConnection& bench, const GaitRunRecordOptions& o, std::ostream& out) {
  if (bench.robot_bench() == nullptr) {
    return std::make_unique<ExerciseVideo>("at a bench: film the robot and add the film with report.sh --video FILE");
  }
  std::unique_ptr<ExerciseVideo> video = open_exercise_video(o.program, !o.video, out);
  video->attach(*bench.robot_bench());
  return video;
}

Provenance provenance_of(BenchConnection& bench, const GaitRunRecordOptions& o) {
  Provenance p;
  p.bench = bench.bench_name();
  if (bench.simulated()) p.seed = o.seed;
  p.command_line = o.command_line;
  p.program = o.program;
  return p;
}

ParameterSet parameters_of(const GaitRunRecordOptions& o, const Gait& gait, const ExerciseVideo& video) {
  ParameterSet parameters = gait_run_parameters(gait, o.plan);
  parameters.emplace("robot", std::filesystem::absolute(o.robot_file).lexically_normal().string());
  parameters.emplace("gait_file", std::filesystem::absolute(o.gait_file).lexically_normal().string());
  parameters.emplace("video", video.status());
  // The program's own file: report.sh --hand-in finds its sources from its build folder.
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) parameters.emplace("executable", executable.string());
  return parameters;
}

double true_x_m(BenchConnection& bench) {
  double x = NAN;
  if (RobotBench* rb = bench.robot_bench()) {
    rb->with_world([&](RobotWorld& w, std::vector<ModuleJointDrive*>&) { x = w.centre_of_mass_m().x(); });
  }
  return x;
}

}  // namespace

GaitRunRecord::GaitRunRecord(BenchConnection& bench, GaitRunRecordOptions options, const Gait& gait,
                             std::ostream& out)
    : bench_(bench),
      out_(out),
      folder_(open_folder(bench, options)),
      video_(open_video(bench, options, out)),
      writer_(folder_, gait_run_columns(), parameters_of(options, gait, *video_), provenance_of(bench, options)),
      log_(writer_, [this] { return true_x_m(bench_); }) {
  fmt::print(out_, "results: {}\n", folder_.directory().string());
}

GaitRunRecord::~GaitRunRecord() {
  // Unfinished (an exception is unwinding): the writer keeps the rows as "interrupted"
  // when it is destroyed; the video so far goes beside them.
  if (!finished_) video_->finish(&folder_.directory(), out_);
}

void GaitRunRecord::attach(GaitStreamer& streamer) {
  streamer_ = &streamer;
  streamer.set_command_observer([this](std::string_view command) { video_->annotate("command", std::string(command)); });
}

GaitCycleCallback GaitRunRecord::cycle_callback() {
  return [this](const GaitCycle& cycle) { return log_.on_cycle(cycle); };
}

double GaitRunRecord::on_segment(const GaitSegmentReport& segment) { return log_.on_segment(segment); }

void GaitRunRecord::finish() {
  if (finished_) throw Error("GaitRunRecord::finish called twice");
  log_.finish(streamer_ ? streamer_->cycles() : 0);
  writer_.finish(RunStatus::complete);
  finished_ = true;  // not before: should summary.json fail, the destructor still keeps the video
  video_->finish(&folder_.directory(), out_);
  const std::vector<std::string> commands = plot_commands(kExercise, folder_.directory());
  if (!commands.empty()) fmt::print(out_, "figures (ex09's, of this run):\n");
  for (const std::string& command : commands) fmt::print(out_, "  {}\n", command);
  fmt::print(out_, "{}\n", plausibility_line(writer_.summary().plausibility));
}

}  // namespace dofbox

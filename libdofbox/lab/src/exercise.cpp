#include "dofbox/lab/exercise.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/base/install_paths.hpp"
#include "dofbox/base/interrupt.hpp"
#include "dofbox/base/strict_number.hpp"
#include "dofbox/base/version.hpp"
#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/i2c_address.hpp"
#include "dofbox/bus/module_commands.hpp"
#include "dofbox/lab/cli_checks.hpp"
#include "dofbox/lab/simulated_operator.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/sim_robot/robot_world.hpp"
#include "exercise_video.hpp"
#include "exercise_view.hpp"
#include "robot_wait_clock.hpp"

namespace dofbox {

ExerciseCli::ExerciseCli(std::string name, std::string title, ExerciseBench bench)
    : name_(std::move(name)), title_(std::move(title)), bench_(bench), app_(title_, name_) {
  const bool at_bench = bench_ == ExerciseBench::module || bench_ == ExerciseBench::robot;
  const bool with_robot = bench_ == ExerciseBench::robot || bench_ == ExerciseBench::robot_model;
  if (at_bench) {
    app_.add_option("--port", options_.port,
                    "serial port of the I2C-RS232 translator (/dev/ttyUSB0, COM3) or a Linux I2C bus (/dev/i2c-1); none = the simulated bench")
        ->check(non_empty("a serial port"));
    app_.add_option("--dialect", options_.dialect, dialect_choices_text())->check(dialect_check());
    app_.add_flag("--force", options_.force_port,
                  "use the port even when another program holds it open (prints a warning)");
    // A slow USB adapter (latency timer 16 ms) or a simulated robot computing its physics
    // before it answers (dofbox-sim --robot on a loaded machine) needs more than 50 ms.
    app_.add_option("--timeout-ms", options_.timeout_ms, "per transaction attempt at a bench")
        ->check(in_range(1.0, 10000.0, "ms"))
        ->capture_default_str();
  }
  if (bench_ == ExerciseBench::module) {
    app_.add_option("--address", options_.address,
                    "I2C address of the module under test, 0x08..0x77 (default: the first found)")
        ->check(i2c_address_check());
  }
  if (with_robot) {
    options_.robot = robot_file("inchworm");
    options_.gait = gait_file("inchworm_wave");
    app_.add_option("--robot", options_.robot, shipped_or_file_help("robot design", "robots"))
        ->transform(shipped_or_file("robots"));
    app_.add_option("--gait", options_.gait, shipped_or_file_help("gait", "gaits"))->transform(shipped_or_file("gaits"));
    app_.add_flag("--no-video", options_.no_video, "no video.mp4 / figures/frames.png of the run");
    app_.add_flag("--view", options_.view,
                  "live 3D view of the robot in a window (simulated, or at a bench posed from the encoders)");
    app_.add_option("--view-screenshot", options_.view_screenshot,
                    "write the live view's last frame to this PNG when the run ends (implies --view)")
        ->check(non_empty("a file"));
    // Bounded below: each bus transaction's reply waits for the physics of its own wire
    // time / speed (a 6-module batch: ~8 ms, so 0.16 s at 0.05 x), which must stay far
    // from the simulated bench's 5 s reply timeout.
    app_.add_option("--view-speed", options_.view_speed,
                    "with --view on the simulated robot: simulated seconds shown per wall second "
                    "(1 = real time; 0 = as fast as it computes), 0 or 0.05 .. 100")
        ->check(CLI::Validator(
            [](std::string& text) {
              const std::string problem = in_range(0.0, 100.0, "x real time")(text);
              if (!problem.empty()) return problem;
              const double v = parse_strict_number(text).value;
              if (v > 0.0 && v < 0.05) return fmt::format("{} is neither 0 (unpaced) nor in 0.05 .. 100 x real time", text);
              return std::string();
            },
            "0 or 0.05 .. 100"))
        ->capture_default_str();
  }
  app_.add_option("--out", options_.out, "results folder (default: results/)")->check(non_empty("a folder"));
  app_.add_option("--seed", options_.seed, "seed of the simulated bench (one per kit; module i drawn with seed + i)")
      ->check(seed_range());
  // --yes and --quick are accepted by every program, so that a script can pass them to
  // all; --help lists them only where they change something.
  app_.add_flag("--yes,-y", options_.yes,
                bench_ == ExerciseBench::robot_model ? "with --view: end without waiting for the window to be closed"
                                                     : "do not wait for Enter after each instruction");
  app_.add_flag("--quick", options_.quick, "fewer measurement points, shorter runs (CI)");
  if (bench_ == ExerciseBench::desk) {
    unlist("--yes");
    unlist("--quick");
  }
  app_.set_version_flag("--version", std::string(name_) + " (dofbox " + kVersion + ")");
  one_line_usage_errors(app_, name_);
}

void ExerciseCli::unlist(const std::string& option) {
  CLI::Option* o = app_.get_option_no_throw(option);
  if (o == nullptr) throw Error(fmt::format("{}: no option {} to unlist", name_, option));
  o->group("");  // CLI11: an option in the empty group is accepted and not listed
}

std::optional<int> ExerciseCli::parse(int argc, char** argv) {
  command_line.assign(argv, argv + argc);
  return parse_command_line(app_, argc, argv);
}

Exercise::Exercise(const ExerciseCli& cli, std::ostream& out, std::istream& in)
    : name_(cli.name()),
      title_(cli.title()),
      kind_(cli.bench()),
      options_(cli.options()),
      command_line_(cli.command_line),
      out_(out),
      tty_(::isatty(STDOUT_FILENO) != 0) {
  fmt::print(out_, "{}\n", title_);
  if (kind_ == ExerciseBench::desk || kind_ == ExerciseBench::robot_model) return;

  BenchOptions bench_options;
  bench_options.port = options_.port;
  bench_options.seed = options_.seed;
  bench_options.dialect = options_.dialect;
  bench_options.force_port = options_.force_port;
  bench_options.timeout_ms = options_.timeout_ms;
  if (kind_ == ExerciseBench::robot && options_.port.empty()) bench_options.robot = options_.robot.string();
  bench_ = std::make_unique<BenchConnection>(bench_options);
  if (SimulatedBench* sim = bench_->simulated_bench()) {
    operator_ = std::make_unique<SimulatedOperator>(*sim, &out_, options_.seed + 1000);
  } else {
    operator_ = std::make_unique<PersonOperator>(in, out_, options_.yes);
  }
  fmt::print(out_, "bench: {} (port {})\n", bench_->bench_name(), bench_->port());
  // At a bench, silence usually means the box speaks another dialect: say what finds out.
  const std::string identify_hint =
      simulated() ? std::string()
                  : fmt::format("; `dofbox --port {} identify` tries every known dialect and shows what the box sent",
                                options_.port);
  std::vector<std::uint8_t> found;
  try {
    found = bus().scan();
  } catch (const TimeoutError& e) {
    if (simulated()) throw;
    throw Error(fmt::format("{} (--dialect {}){}", e.what(), options_.dialect, identify_hint));
  }
  if (found.empty()) {
    throw Error(fmt::format("{}: no DOF BOX module answered; check power, the I2C cable and the translator{}",
                            bench_->port(), identify_hint));
  }
  if (kind_ == ExerciseBench::robot) {
    for (const RobotModule& m : robot().modules) modules_.push_back(static_cast<std::uint8_t>(m.i2c_address));
    std::vector<std::uint8_t> missing;
    for (std::uint8_t a : modules_) {
      if (std::find(found.begin(), found.end(), a) == found.end()) missing.push_back(a);
    }
    if (!missing.empty()) {
      throw Error(fmt::format("{}: the robot's module(s) {} do not answer (found {}); check the robot file's "
                              "addresses and the cabling",
                              options_.robot.string(), format_i2c_addresses(missing), format_i2c_addresses(found)));
    }
    module_ = modules_.front();
    fmt::print(out_, "robot {}: {} modules at {}\n", robot().name, modules_.size(), format_i2c_addresses(modules_));
    ensure_view();
    video_ = open_exercise_video(name_, options_.no_video, out_);
    if (RobotBench* rb = simulated_robot()) {
      video_->attach(*rb, view_.get());
      if (view_ && view_->paced()) {
        wait_clock_ = std::make_unique<RobotWaitClock>(bench_->clock(), *rb);
        // The window's first frame, waited for here, where no bus transaction waits.
        const std::int64_t drawn = view_->frames_drawn();
        rb->with_world([&](RobotWorld& w, std::vector<ModuleJointDrive*>&) { view_->offer(w, bench_->clock().now_s()); });
        view_->wait_until_drawn(drawn, 10.0);
      }
    } else if ((view_ && view_->is_open()) || video_->recording()) {
      // A real bench: the poses come from the bus cycles (pose_sink()).
      bench_poses_ = std::make_unique<BenchPoses>(robot(), view_.get(), video_->recording());
    }
    guard_motors();
    return;
  }
  modules_ = found;
  if (options_.address.empty()) {
    module_ = modules_.front();
  } else {
    module_ = parse_i2c_address(options_.address, "--address");
    if (std::find(modules_.begin(), modules_.end(), module_) == modules_.end()) {
      throw Error(fmt::format("--address {}: no module answers there (found {})", format_i2c_address(module_),
                              format_i2c_addresses(modules_)));
    }
  }
  fmt::print(out_, "modules found: {}; under test: {}\n", format_i2c_addresses(modules_), format_i2c_address(module_));
  guard_motors();
}

void Exercise::guard_motors() {
  // The simulated bench runs in simulated time and its operator never keeps a person
  // waiting: nothing to guard there, and its transactions (hence its data) stay as they are.
  auto* person = dynamic_cast<PersonOperator*>(operator_.get());
  if (simulated() || person == nullptr) return;
  for (std::uint8_t a : modules_) arm_watchdog(bus(), a, kBenchWatchdogTimeout_s);
  // Five refreshes per watchdog time: one late or retried transaction does not trip it.
  person->set_keep_alive(
      [this] {
        for (std::uint8_t a : modules_) bus().get_raw(a, "status");
      },
      kBenchWatchdogTimeout_s / 5.0);
  fmt::print(out_, "watchdog: {:.0f} ms on {}: a motor stops when this program cannot reach it\n",
             kBenchWatchdogTimeout_s * 1e3, format_i2c_addresses(modules_));
}

Exercise::~Exercise() { stop_motors(); }

BenchConnection& Exercise::bench() {
  if (!bench_) throw Error(fmt::format("{} runs without a bench (no bus, no clock)", name_));
  return *bench_;
}

BenchOperator& Exercise::bench_operator() {
  if (!operator_) throw Error(fmt::format("{} runs without a bench (no operator)", name_));
  return *operator_;
}

const RobotDescription& Exercise::robot() {
  if (!robot_) robot_ = load_robot_description(options_.robot);
  return *robot_;
}

const Gait& Exercise::gait() {
  if (!gait_) gait_ = load_gait(options_.gait, robot());
  return *gait_;
}

Clock& Exercise::clock() { return wait_clock_ ? *wait_clock_ : bench().clock(); }

SimulatedBench* Exercise::simulated_bench() { return bench_ ? bench_->simulated_bench() : nullptr; }

RobotBench* Exercise::simulated_robot() { return bench_ ? bench_->robot_bench() : nullptr; }

void Exercise::annotate(const std::string& text, const std::string& key) {
  if (bench_poses_) {
    bench_poses_->annotate(key, text);  // the view now, the video when it is made
    return;
  }
  if (video_) video_->annotate(key, text);
  if (view_) view_->annotate(key, text);
}

ExerciseView* Exercise::ensure_view() {
  if (!view_ && (options_.view || !options_.view_screenshot.empty())) {
    // At a bench the poses come at the bus's own (real) pace: nothing to hold back.
    view_ = std::make_unique<ExerciseView>(name_, options_.view_screenshot, simulated() ? options_.view_speed : 0.0,
                                           out_);
  }
  return view_.get();
}

PoseSink* Exercise::pose_sink() { return bench_poses_.get(); }

std::function<void(std::string_view)> Exercise::annotator() {
  return [this](std::string_view command) { annotate(std::string(command)); };
}

void Exercise::film(RobotWorld& world) {
  ensure_view();
  if (!video_) {
    video_ = open_exercise_video(name_, options_.no_video, out_);
    if (writer_) writer_->summary().parameters.insert_or_assign("video", video_->status());
  }
  video_->film(world, view_.get());
}

void Exercise::photograph(const std::string& mjcf) {
  const std::string status = write_robot_photos(mjcf, folder().figures_directory(), out_);
  results().summary().parameters.insert_or_assign("photos", status);
  if (ExerciseView* view = ensure_view(); view != nullptr && view->is_open()) {
    RobotWorld design(robot(), nominal_module_parameters());
    view->annotate("pose", "the design, zero pose");
    view->offer(design, 0.0);
    if (!options_.yes) {
      fmt::print(out_, "view: close the window (Q) to end\n");
      out_.flush();
      view->wait_until_closed();
    }
  }
}

std::string Exercise::video_status() const { return video_ ? video_->status() : std::string(); }

void Exercise::finish_video() noexcept {
  if (view_) view_->close(out_);
  if (video_ && bench_poses_ && video_->recording()) {
    try {
      fmt::print(out_, "video: rendering {} bus cycles of encoder readings\n", bench_poses_->cycles());
      out_.flush();
      bench_poses_->replay(*video_);
      fmt::print(out_, "video: the base placed by contact odometry moved {:+.1f} mm along x (centre of mass {:+.1f} mm)\n",
                 bench_poses_->replayed_moved_m() * 1e3, bench_poses_->replayed_centre_of_mass_moved_m() * 1e3);
    } catch (const std::exception& e) {
      std::cerr << "video: " << e.what() << "\n";
    }
  }
  if (video_) video_->finish(folder_ ? &folder_->directory() : nullptr, out_);
}

void Exercise::step(const std::string& text) {
  ++step_;
  fmt::print(out_, "\nStep {}: {}\n", step_, text);
  out_.flush();
}

void Exercise::progress(std::size_t done, std::size_t total, const std::string& label) {
  if (!tty_ || total == 0) return;
  const int width = 30;
  const int filled = static_cast<int>(std::lround(width * static_cast<double>(done) / static_cast<double>(total)));
  fmt::print(out_, "\r  [{}{}] {}/{} {}", std::string(static_cast<std::size_t>(filled), '#'),
             std::string(static_cast<std::size_t>(width - filled), ' '), done, total, label);
  if (done == total) fmt::print(out_, "\n");
  out_.flush();
}

ResultWriter& Exercise::open_results(std::vector<CsvColumn> columns, ParameterSet parameters) {
  if (writer_) throw Error("open_results called twice");
  const std::filesystem::path root = options_.out.empty() ? ResultFolder::default_root() : options_.out;
  folder_ = std::make_unique<ResultFolder>(root, name_, simulated());
  Provenance provenance;
  provenance.bench = bench_ ? bench_->bench_name() : "simulated";
  if (simulated()) provenance.seed = options_.seed;
  provenance.command_line = command_line_;
  provenance.inputs = inputs_;
  if (kind_ == ExerciseBench::module) parameters.emplace("module_address", static_cast<double>(module_));
  if (kind_ == ExerciseBench::robot || kind_ == ExerciseBench::robot_model) {
    parameters.emplace("robot", options_.robot.string());
  }
  if (video_) parameters.emplace("video", video_->status());
  writer_ = std::make_unique<ResultWriter>(*folder_, std::move(columns), std::move(parameters), provenance);
  for (const auto& [name, reason] : suspect_marks_) writer_->plausibility().check(name, false, reason);
  fmt::print(out_, "results: {}\n", folder_->directory().string());
  return *writer_;
}

void Exercise::record_input(ProvenanceInput input) {
  if (writer_) writer_->summary().provenance.inputs.push_back(input);
  inputs_.push_back(std::move(input));
}

void Exercise::mark_suspect(std::string name, std::string reason) {
  if (writer_) writer_->plausibility().check(name, false, reason);
  suspect_marks_.emplace_back(std::move(name), std::move(reason));
}

void Exercise::end_results(RunStatus status, const std::string& reason) noexcept {
  if (!writer_ || writer_->finished()) return;
  try {
    writer_->finish(status, reason);
  } catch (const std::exception& e) {
    std::cerr << fmt::format("{}: could not write summary.json / data.mat ({}); data.csv holds the rows\n", name_,
                             e.what());
  }
}

ResultWriter& Exercise::results() {
  if (!writer_) throw Error("results() before open_results()");
  return *writer_;
}

const ResultFolder& Exercise::folder() const {
  if (!folder_) throw Error("folder() before open_results()");
  return *folder_;
}

void Exercise::wait(double duration_s) {
  // A long wait is cut into slices with a bus read between them: it keeps the module
  // watchdog fed (armed so that a crashed program stops the motor) and lets Ctrl-C
  // be seen promptly. Short waits (sampling periods) cost no transaction.
  constexpr double keep_alive_period_s = 0.05;
  double left = duration_s;
  while (left > 0.0) {
    check_interrupt();
    const double slice = std::min(left, keep_alive_period_s);
    clock().sleep_for(slice);
    left -= slice;
    if (left > 0.0) {
      // A robot at a bench holds every joint: each module's watchdog needs the read.
      if (simulated() || kind_ != ExerciseBench::robot) {
        bus().get_raw(module_, "status");
      } else {
        for (std::uint8_t a : modules_) bus().get_raw(a, "status");
      }
    }
  }
  check_interrupt();
}

void Exercise::stop_motors() noexcept {
  if (!bench_) return;
  const std::size_t failed = bench_->bus().stop_all(modules_);
  if (failed > 0) {
    std::cerr << fmt::format("WARNING: {} module(s) did not confirm motor off: switch the power off\n", failed);
  }
}

std::vector<std::string> plot_commands(const std::string& exercise, const std::filesystem::path& run_folder) {
  // The Octave function of each exercise (scripts/octave/<name>.m).
  static const std::pair<const char*, const char*> octave[] = {
      {"ex01", "plot_torque_data"}, {"ex02", "plot_backlash"},        {"ex03", "plot_resolution"},
      {"ex04", "plot_bode"},        {"ex05", "plot_pd_design"},       {"ex06", "plot_step"},
      {"ex07", "plot_robot_design"}, {"ex08", "plot_joint_trajectory"}, {"ex09", "plot_gait_control"},
      {"ex10", "plot_robot_speed"}, {"ex11", "plot_max_mass"}};
  const std::filesystem::path scripts = data_directory().parent_path() / "scripts";
  const std::string number = exercise.substr(0, 4);
  const std::filesystem::path python = scripts / fmt::format("plot_{}.py", number);
  std::vector<std::string> commands;
  std::error_code ec;
  const std::string folder = std::filesystem::absolute(run_folder, ec).lexically_normal().string();
  if (std::filesystem::is_regular_file(python, ec)) {
    // The interpreter with matplotlib is found by the script beside it (a bare python3
    // on PATH may lack it).
    commands.push_back(
        fmt::format("\"$({})\" {} {}", (scripts / "python_with_matplotlib.sh").string(), python.string(), folder));
  }
  for (const auto& [n, function] : octave) {
    if (number == n && std::filesystem::is_regular_file(scripts / "octave" / (std::string(function) + ".m"), ec)) {
      commands.push_back(fmt::format("octave --no-gui --eval \"addpath('{}'); {}('{}')\"",
                                     (scripts / "octave").string(), function, folder));
    }
  }
  return commands;
}

namespace {

// The program's last line: whether its results passed their plausibility checks,
// highlighted on a terminal when they did not.
void print_result_status(const Plausibility& plausibility) {
  const std::string line = plausibility_line(plausibility);
  if (plausibility.suspect() && ::isatty(STDOUT_FILENO) != 0) {
    fmt::print("\033[1;31m{}\033[0m\n", line);
  } else {
    fmt::print("{}\n", line);
  }
}

}  // namespace

int run_exercise(ExerciseCli& cli, int argc, char** argv, const std::function<void(Exercise&)>& body) {
  if (auto code = cli.parse(argc, argv)) return *code;
  install_interrupt_handlers();
  std::unique_ptr<Exercise> exercise;
  try {
    exercise = std::make_unique<Exercise>(cli, std::cout, std::cin);
    body(*exercise);
    exercise->stop_motors();
    exercise->finish_video();
    if (exercise->has_results()) {
      fmt::print("\ndone: results in {}\n", exercise->folder().directory().string());
      const std::vector<std::string> commands = plot_commands(cli.name(), exercise->folder().directory());
      if (!commands.empty()) fmt::print("figures:\n");
      for (const std::string& command : commands) fmt::print("  {}\n", command);
      print_result_status(exercise->results().summary().plausibility);
    }
    return 0;
  } catch (const Interrupted& e) {
    if (exercise) {
      exercise->stop_motors();
      exercise->end_results(RunStatus::interrupted, interrupt_reason());
      exercise->finish_video();
    }
    std::cerr << "\n" << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {
    if (exercise) {
      exercise->stop_motors();
      exercise->end_results(RunStatus::failed, e.what());
      exercise->finish_video();
    }
    std::cout.flush();  // what was printed before comes first; the error is one line of its own
    std::cerr << cli.name() << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace dofbox

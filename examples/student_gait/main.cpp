// student_gait: walks a DOF BOX II robot forwards and backwards (handout exercise 9),
// from the keyboard or from a plan, on a real bench (--port) or on the simulated robot
// (no --port: the robot in MuJoCo, every joint a simulated module behind a
// pseudo-terminal, reached over the same bus road as the hardware).
//
//   student_gait --plan forward:2,stop:1,backward:2     # periods; stop in seconds
//   student_gait --port /dev/ttyUSB0                    # keys: f, b, s, q + Enter
//
// Each run writes a result folder like ex09's (dofbox/lab/gait_run_record.hpp):
// RESULTS/ex09_gait_control/programs/student_gait/ with data.csv, summary.json and, on
// the simulated robot, video.mp4; scripts/report.sh shows it in exercise 9's section.
// Ctrl-C stops every motor. docs/writing-your-own-program.md explains each piece.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/base/interrupt.hpp"
#include "dofbox/lab/bench_connection.hpp"
#include "dofbox/lab/gait_run_record.hpp"
#include "dofbox/lab/gait_streaming.hpp"
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/robot/robot_gait.hpp"

#include "keyboard.hpp"
#include "motors_off_guard.hpp"
#include "simulated_truth.hpp"

namespace {

using namespace student_gait;

struct Options {
  std::string port;                 // empty: the simulated robot
  std::string robot{"inchworm"};    // a name of the shipped data (P/share/dofbox/robots/) or a file
  std::string gait{"inchworm_wave"};
  std::string plan;                 // empty: the keyboard
  std::string dialect{"checked"};
  std::string out;                  // results folder; empty: DOFBOX_RESULTS_DIR or ./results
  bool no_video{false};
  std::vector<std::string> command_line;
};

constexpr double kWatchdog_s = 0.5;

/// A usage error found after parsing the command line (exit status 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A name of the shipped data ("inchworm") or the path of a file of one's own.
std::filesystem::path data_file(const std::string& name_or_path, std::filesystem::path (*shipped)(std::string_view)) {
  const bool is_path = name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".toml");
  return is_path ? std::filesystem::path(name_or_path) : shipped(name_or_path);
}

std::string degrees(const std::vector<double>& angles_rad) {
  std::string text;
  for (double a : angles_rad) text += fmt::format(" {:+6.1f}", a * 180.0 / std::numbers::pi);
  return text;
}

int run(const Options& o) {
  dofbox::install_interrupt_handlers();  // Ctrl-C: the streaming loop throws Interrupted
  const std::filesystem::path robot_path = data_file(o.robot, dofbox::robot_file);
  const dofbox::RobotDescription robot = dofbox::load_robot_description(robot_path);
  const std::filesystem::path gait_path = data_file(o.gait, dofbox::gait_file);
  const dofbox::Gait gait = dofbox::load_gait(gait_path, robot);
  std::vector<dofbox::GaitSegment> plan;
  try {
    plan = dofbox::parse_gait_plan(o.plan, gait.period_s);
  } catch (const dofbox::Error& e) {
    throw UsageError(e.what());
  }
  std::vector<std::uint8_t> joints;
  for (const dofbox::RobotModule& m : robot.modules) joints.push_back(static_cast<std::uint8_t>(m.i2c_address));

  // The bench: the translator on --port, or the simulated robot at the robot file's
  // addresses behind a pseudo-terminal.
  dofbox::BenchOptions bench_options;
  bench_options.port = o.port;
  bench_options.dialect = o.dialect;
  if (o.port.empty()) bench_options.robot = robot_path.string();
  dofbox::BenchConnection bench(bench_options);
  std::cout << fmt::format("robot {} ({} joints, {}), gait {}, bench {} (port {})\n", robot.name, joints.size(),
                           robot_path.string(), gait.name, bench.bench_name(), bench.port());

  // The result folder (and, simulated, the video) of this run, as ex09 writes it.
  dofbox::GaitRunRecord record(bench,
                               {.program = "student_gait",
                                .command_line = o.command_line,
                                .results_root = o.out,
                                .robot_file = robot_path,
                                .gait_file = gait_path,
                                .plan = o.plan,
                                .video = !o.no_video},
                               gait, std::cout);
  dofbox::GaitStreamer streamer(bench.bus(), bench.clock(), joints, gait);
  record.attach(streamer);
  MotorsOffGuard motors_off(bench.bus(), joints);  // from here on, every exit turns the motors off
  if (!plan.empty()) {
    // A plan keeps the bus busy, so arm each module's watchdog: should this program
    // die, every motor stops 0.5 s later. (Not at the keyboard: the prompt is silent.)
    for (std::uint8_t joint : joints) bench.bus().set(joint, "watchdog_timeout", kWatchdog_s);
  }
  streamer.program_joints();                       // position control, robot joint gains, at 0 rad
  const double x_start_m = simulated_centre_of_mass_x_m(bench);

  // After each segment: what it did, what the encoders read and (simulated robot)
  // where the robot's centre of mass is relative to the start.
  auto report = [&](const dofbox::GaitSegmentReport& r) {
    record.on_segment(r);
    std::cout << fmt::format("{} {:.2f} s: {:.0f} bus cycles/s, joints [deg]{}",
                             dofbox::gait_command_name(r.segment.command), r.end_s - r.start_s, r.cycle_rate_Hz,
                             degrees(streamer.positions_rad()));
    if (const double x_m = simulated_centre_of_mass_x_m(bench); !std::isnan(x_m)) {
      std::cout << fmt::format(", centre of mass x {:+.1f} mm", (x_m - x_start_m) * 1e3);
    }
    std::cout << std::endl;
  };
  if (!plan.empty()) {
    streamer.run(plan, record.cycle_callback(), report);
  } else {
    while (const std::optional<dofbox::GaitSegment> segment = next_key_segment(std::cin, std::cout, gait.period_s)) {
      report(streamer.run(*segment, record.cycle_callback()));
    }
    dofbox::check_interrupt();  // Ctrl-C at the prompt
  }
  const double x_end_m = simulated_centre_of_mass_x_m(bench);
  if (std::isnan(x_end_m)) {
    std::cout << "done; measure the distance travelled with a ruler\n";
  } else {
    std::cout << fmt::format("done; centre of mass travelled {:+.1f} mm\n", (x_end_m - x_start_m) * 1e3);
  }
  record.finish();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Walks a DOF BOX II robot forwards and backwards (handout exercise 9)", "student_gait"};
  app.add_option("--port", o.port, "translator's serial port (default: the simulated robot)");
  app.add_option("--robot", o.robot, "robot: a name of the shipped data or a robot file")->capture_default_str();
  app.add_option("--gait", o.gait, "gait: a name of the shipped data or a gait file")->capture_default_str();
  app.add_option("--plan", o.plan, "e.g. forward:2,stop:1,backward:2 (periods; stop in s); default: the keyboard");
  app.add_option("--dialect", o.dialect, dofbox::dialect_choices_text())->capture_default_str();
  app.add_option("--out", o.out, "results folder (default: DOFBOX_RESULTS_DIR or ./results)");
  app.add_flag("--no-video", o.no_video, "no video.mp4 of the simulated robot");
  o.command_line.assign(argv, argv + argc);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help: 0; a usage error: 2
  }
  try {
    return run(o);
  } catch (const UsageError& e) {
    std::cerr << "student_gait: " << e.what() << "\n";
    return 2;
  } catch (const dofbox::Interrupted& e) {
    std::cerr << "student_gait: " << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "student_gait: " << e.what() << "\n";
    return 1;
  }
}

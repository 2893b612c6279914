// dofbox-view: the live 3D view of a robot of DOF BOX II modules (issue 11).
//
//   dofbox-view --robot data/robots/inchworm.toml --gait data/gaits/inchworm_wave.toml
//       the simulated robot (MuJoCo, every joint a full simulated module) walking the
//       gait in real time; without --gait it stands in its zero pose.
//   dofbox-view --robot R --port /dev/ttyUSB0
//       a real robot: every bus cycle reads each module's encoder position and position
//       setpoint (reads only: nothing is written, no motor is touched) and poses the
//       robot description with them, the setpoints as a translucent ghost. The base is
//       not measured: contact odometry places it (sim_robot/encoder_posed_robot.hpp).
//
// --screenshot FILE with --frames N (default 30) or --seconds S: writes the window's
// picture as a PNG after N frames drawn (or S seconds) and exits 0 (the CI test runs
// this under Xvfb). Mouse: left drag orbits, wheel zooms, R resets, Q / Esc closes.
// Exit codes: 0 done, 1 runtime failure (one line on stderr), 2 bad command line.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/base/interrupt.hpp"
#include "dofbox/base/version.hpp"
#include "dofbox/bus/i2c_address.hpp"
#include "dofbox/bus/module_bus.hpp"
#include "dofbox/lab/bench_connection.hpp"
#include "dofbox/lab/cli_checks.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/robot/robot_gait.hpp"
#include "dofbox/sim_robot/gait_playback.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/sim_robot/encoder_posed_robot.hpp"
#include "dofbox/sim_robot/robot_view_window.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

using namespace dofbox;

namespace {

constexpr const char* kProgram = "dofbox-view";

struct ViewToolOptions {
  std::string robot;
  std::string gait;
  std::string port;
  std::string dialect{"checked"};
  bool force_port{false};
  std::string screenshot;
  std::int64_t frames{0};
  double seconds{0.0};
  int width{960};
  int height{540};
};

using WallClock = std::chrono::steady_clock;
double seconds_since(WallClock::time_point start) {
  return std::chrono::duration<double>(WallClock::now() - start).count();
}

// Whether the main loop goes on: the window is open and --seconds has not run out.
bool keep_going(const RobotViewWindow& window, const ViewToolOptions& o, WallClock::time_point start) {
  check_interrupt();
  if (!window.is_open()) return false;
  return !(o.seconds > 0.0 && seconds_since(start) >= o.seconds);
}

// The simulated robot, stepped to the wall clock (real time) and shown after each catch-up.
void show_simulated(RobotViewWindow& window, const RobotDescription& robot, const ViewToolOptions& o) {
  ModuleDrivenWorld world = make_module_driven_world(robot, nominal_module_parameters());
  std::optional<Gait> gait;
  if (!o.gait.empty()) {
    gait = load_gait(o.gait, robot);
    play_gait_with_modules(world, *gait, GaitDirection::forwards);
  }
  window.annotate("robot", robot.name + " (simulated)");
  window.annotate("gait", gait ? gait->name + ", forwards" : std::string("none: zero pose"));
  const auto start = WallClock::now();
  RobotWorld& w = *world.world;
  while (keep_going(window, o, start)) {
    // At most 0.1 s of physics per catch-up: a slow machine runs slower than real
    // time rather than never drawing.
    const double target_s = std::min(seconds_since(start), w.time_s() + 0.1);
    while (w.time_s() < target_s) w.step();
    window.offer(w, w.time_s());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// A robot behind a port: encoder positions and setpoints, read every bus cycle.
void show_bench(RobotViewWindow& window, const RobotDescription& robot, const ViewToolOptions& o) {
  BenchOptions bench_options;
  bench_options.port = o.port;
  bench_options.dialect = o.dialect;
  bench_options.force_port = o.force_port;
  BenchConnection bench(bench_options);
  ModuleBus& bus = bench.bus();
  std::vector<std::uint8_t> joints;
  for (const RobotModule& m : robot.modules) joints.push_back(static_cast<std::uint8_t>(m.i2c_address));
  const std::vector<std::uint8_t> found = bus.scan();
  std::vector<std::uint8_t> missing;
  for (std::uint8_t a : joints) {
    if (std::find(found.begin(), found.end(), a) == found.end()) missing.push_back(a);
  }
  if (!missing.empty()) {
    throw Error(fmt::format("{}: the robot's module(s) {} do not answer on {} (found {})", o.robot,
                            format_i2c_addresses(missing), o.port, format_i2c_addresses(found)));
  }
  const RegisterInfo* position = bus.map().find("encoder_position");
  const RegisterInfo* setpoint = bus.map().find("position_setpoint");
  if (position == nullptr || setpoint == nullptr) throw Error("register map lacks encoder_position / position_setpoint");
  std::vector<CycleRead> reads;
  for (std::uint8_t a : joints) reads.push_back({a, position});
  for (std::uint8_t a : joints) reads.push_back({a, setpoint});
  EncoderPosedRobot posed(robot);  // the base by contact odometry, as the exercises' view and video
  window.annotate("robot", fmt::format("{} at {}", robot.name, o.port));
  window.annotate("pose", kEncoderPoseNote);
  window.annotate("ghost", "the position setpoints");
  std::vector<double> angles(joints.size());
  std::vector<double> targets(joints.size());
  const auto start = WallClock::now();
  std::size_t cycles = 0;
  while (keep_going(window, o, start)) {
    const std::vector<std::int64_t> raw = bus.cycle({}, reads);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      angles[j] = position->to_si(raw[j]);
      targets[j] = setpoint->to_si(raw[joints.size() + j]);
    }
    const RobotWorld& measured = posed.pose(angles);
    window.offer(measured, seconds_since(start), &posed.pose_commanded(targets));
    ++cycles;
  }
  const double span = seconds_since(start);
  fmt::print("bus: {} cycles in {:.1f} s ({:.0f} cycles/s); the base moved {:+.1f} mm by contact odometry\n", cycles,
             span, span > 0 ? static_cast<double>(cycles) / span : 0.0, posed.moved_m() * 1e3);
}

}  // namespace

int main(int argc, char** argv) {
  ViewToolOptions o;
  CLI::App app("dofbox-view: a live 3D view of the simulated robot or, with --port, of a real one", kProgram);
  app.add_option("--robot", o.robot, shipped_or_file_help("robot design", "robots"))
      ->required()
      ->transform(shipped_or_file("robots"));
  app.add_option("--gait", o.gait, shipped_or_file_help("simulated robot: walk this gait", "gaits") + "; default: stand still")
      ->transform(shipped_or_file("gaits"));
  auto* port = app.add_option("--port", o.port, "serial port of the translator (or a dofbox-sim link): a real robot")
                   ->check(non_empty("a serial port"));
  app.add_option("--dialect", o.dialect, dialect_choices_text())
      ->check(dialect_check())
      ->needs(port);
  app.add_flag("--force", o.force_port, "use the port even when another program holds it open")->needs(port);
  auto* shot = app.add_option("--screenshot", o.screenshot, "write the window's picture to this PNG and exit")
                   ->check(non_empty("a file"));
  auto* frames = app.add_option("--frames", o.frames, "with --screenshot: after this many frames drawn (default 30)")
                     ->check(integer_in_range(1, 100000))
                     ->needs(shot);
  app.add_option("--seconds", o.seconds, "close after this many seconds (with --screenshot: then write it)")
      ->check(in_range(0.01, 86400.0, "s"))
      ->excludes(frames);
  app.add_option("--width", o.width, "window width [pixels]")->check(integer_in_range(160, 4096));
  app.add_option("--height", o.height, "window height [pixels]")->check(integer_in_range(120, 4096));
  app.set_version_flag("--version", std::string(kProgram) + " (dofbox " + kVersion + ")");
  one_line_usage_errors(app, kProgram);
  if (auto code = parse_command_line(app, argc, argv)) return *code;
  if (!o.gait.empty() && !o.port.empty()) {
    std::cerr << kProgram << ": error: --gait: a real robot (--port) walks what its program sends; "
              << "--gait is for the simulated robot (--help lists the options)\n";
    return kExitUsage;
  }
  install_interrupt_handlers();
  try {
    const RobotDescription robot = load_robot_description(o.robot);
    ViewOptions vo;
    vo.width = o.width;
    vo.height = o.height;
    vo.title = fmt::format("dofbox-view: {}{}", robot.name, o.port.empty() ? " (simulated)" : " at " + o.port);
    if (!o.screenshot.empty()) {
      vo.screenshot = o.screenshot;
      vo.screenshot_after_frames = o.seconds > 0.0 ? 0 : (o.frames > 0 ? o.frames : 30);
    }
    RobotViewWindow window(vo);
    fmt::print("window: {} x {} ({}); left drag orbits, wheel zooms, R resets, Q closes\n", o.width, o.height,
               window.gl_renderer());
    std::fflush(stdout);
    if (o.port.empty()) {
      show_simulated(window, robot, o);
    } else {
      show_bench(window, robot, o);
    }
    window.close();
    const double span = window.drawing_span_s();
    const std::int64_t drawn = window.frames_drawn();
    fmt::print("view: {} frames drawn ({:.1f} frames/s) of {} poses offered\n", drawn,
               span > 0.0 ? static_cast<double>(drawn - 1) / span : 0.0, window.poses_offered());
    const ViewCamera camera = window.camera();
    fmt::print("camera: azimuth {:.1f} deg, elevation {:.1f} deg, distance {:.3f} m\n", camera.azimuth_deg,
               camera.elevation_deg, camera.distance_m);
    if (!o.screenshot.empty()) fmt::print("screenshot: {}\n", o.screenshot);
    return kExitDone;
  } catch (const Interrupted&) {
    return 130;
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
}

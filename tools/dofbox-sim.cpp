// dofbox-sim: the simulated bench as a serial port. Six (--modules) simulated modules
// behind an emulated translator on a pseudo-terminal; any program opens the printed
// /dev/pts/N (or the --link path) as it would /dev/ttyUSB0. Runs in (scaled) real
// time: the modules are advanced lazily to the clock's present at every transaction
// (and a few times a second while idle). Fixture actions (inertia, bar, obstacle,
// push, reset) and ground truth (angle, time) come in on a line protocol over stdin
// and/or a Unix-domain socket (--control PATH). docs/protocol.md, "dofbox-sim".
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/i2c_address.hpp"
#include "dofbox/base/clock.hpp"
#include "dofbox/base/errors.hpp"
#include "dofbox/base/interrupt.hpp"
#include "dofbox/base/strict_number.hpp"
#include "dofbox/base/version.hpp"
#include "dofbox/lab/cli_checks.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/sim/pty_device_host.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/sim/simulated_bench.hpp"
#include "dofbox/bus/translator_codec.hpp"
#include "dofbox/sim/translator_device.hpp"

namespace fs = std::filesystem;
using namespace dofbox;

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct SimOptions {
  int modules{6};
  std::uint64_t seed{1};
  std::string dialect{"checked"};
  int firmware{-1};  // usb-iss / usb-i2c: the emulated adapter's firmware (-1: the latest)
  bool pace{true};
  double speed{1.0};
  std::string link;
  std::string control;
  bool stdin_commands{true};
  // Faults (FaultPlan).
  double corrupt_rate{0.0};
  double corrupt_request_rate{0.0};
  std::size_t drop_every{0};
  std::size_t silent_after{0};
  std::string nack_address;
  std::size_t hang_up_after{0};
  std::size_t reset_after{0};
  std::uint32_t fault_seed{42};
  std::string robot;  // a robot file: serve the simulated MuJoCo robot instead
};


/// What a fixture command may ask of the simulated bench: physical ranges, so that a
/// typo (1e308 N) cannot throw the output shaft to 1.7e7 rad or wrap the encoder.
struct PhysicalRange {
  const char* what;
  double min;
  double max;
  const char* unit;
};
// Ten times the heaviest load of the handout (5.52 g m^2, exercise 5).
constexpr PhysicalRange kInertiaRange{"added inertia", 0.0, 0.05, "kg m^2"};
// Twice a module's rating (about 1 N m): enough to overload it on purpose.
constexpr PhysicalRange kBarRange{"gravity torque amplitude m g l", 0.0, 2.0, "N m"};
// One turn of the output shaft.
constexpr PhysicalRange kObstacleRange{"obstacle angle", -180.0, 180.0, "deg"};
// A firm push by hand at the rod end (10 N m at 0.2 m, ten times the rating).
constexpr PhysicalRange kPushRange{"force at the rod end", -50.0, 50.0, "N"};

double parse_number(const std::string& text, const PhysicalRange& range) {
  const StrictNumber number = parse_strict_number(text);
  if (!number.ok()) {
    throw RangeError(fmt::format("'{}' is {} ({} in {})", text, number.problem, range.what, range.unit));
  }
  const double value = number.value;
  if (value < range.min || value > range.max) {
    throw RangeError(fmt::format("{} {} {} is outside {} .. {} {}", range.what, text, range.unit, range.min,
                                 range.max, range.unit));
  }
  return value;
}

// What the translator talks to: the simulated bench of single modules, or (--robot)
// the simulated MuJoCo robot, whose modules answer at the robot file's addresses. The
// bench's fixture commands then answer "not available"; `robot` reports its position.
struct SimTarget {
  std::unique_ptr<Clock> clock;
  std::unique_ptr<SimulatedBench> bench;
  std::unique_ptr<RobotBench> robot;
  I2cTarget& target() { return robot ? static_cast<I2cTarget&>(*robot) : *bench; }
  void catch_up() {
    if (robot) robot->catch_up();
    else bench->catch_up();
  }
};

SimTarget make_target(const SimOptions& o) {
  SimTarget t;
  t.clock = std::make_unique<ScaledWallClock>(o.speed);
  if (!o.robot.empty()) {
    RobotBenchOptions robot_options;
    robot_options.seed = o.seed;
    t.robot = std::make_unique<RobotBench>(load_robot_description(o.robot), nominal_module_parameters(),
                                           *t.clock, robot_options);
    return t;
  }
  SimulatedBenchOptions bench_options;
  bench_options.modules = o.modules;
  bench_options.seed = o.seed;
  t.bench = std::make_unique<SimulatedBench>(nominal_module_parameters(), *t.clock, bench_options);
  return t;
}

FaultPlan make_faults(const SimOptions& o) {
  FaultPlan f;
  if (o.corrupt_rate < 0.0 || o.corrupt_rate > 1.0 || o.corrupt_request_rate < 0.0 || o.corrupt_request_rate > 1.0) {
    throw RangeError("corruption rates are probabilities per byte, 0..1");
  }
  f.corrupt_reply_rate = o.corrupt_rate;
  f.corrupt_request_rate = o.corrupt_request_rate;
  f.seed = o.fault_seed;
  f.drop_every_nth_reply = o.drop_every;
  f.silent_after_frames = o.silent_after;
  if (!o.nack_address.empty()) f.nack_address = parse_i2c_address(o.nack_address, "--nack-address");
  f.hang_up_after_frames = o.hang_up_after;
  f.reset_module_after_frames = o.reset_after;
  return f;
}

// ---- the control line protocol ----

struct CommandResult {
  std::string reply;  // "ok ..." or "error: ..."
  bool quit{false};
};

class Controller {
 public:
  Controller(SimTarget& target, const PtyDeviceHost& host) : target_(target), host_(host) {}

  CommandResult run(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    // Every line gets exactly one reply, an empty one too (a client waits for it).
    if (line.find('\0') != std::string::npos) {
      return {fmt::format("error: NUL byte at position {} of the command", line.find('\0')), false};
    }
    if (words.empty()) return {"error: empty command (try: help)", false};
    try {
      return {dispatch(words), words[0] == "quit"};
    } catch (const std::exception& e) {
      return {fmt::format("error: {}", e.what()), false};
    }
  }

 private:
  static void expect_args(const std::vector<std::string>& w, std::size_t n, const char* usage) {
    if (w.size() != n) throw Error(fmt::format("usage: {}", usage));
  }

  std::string dispatch_robot(const std::vector<std::string>& w) {
    const std::string& cmd = w[0];
    RobotBench& robot = *target_.robot;
    if (cmd == "help") return "ok commands (robot): robot | modes | time | modules | quit";
    if (cmd == "modes") {
      // Ground truth without a bus transaction: reading it does not feed a watchdog.
      expect_args(w, 1, "modes");
      std::string out = "ok modes";
      robot.with_world([&](RobotWorld&, std::vector<ModuleJointDrive*>& drives) {
        for (std::size_t i = 0; i < drives.size() && i < robot.robot().modules.size(); ++i) {
          out += fmt::format(" 0x{:02X} {}", robot.robot().modules[i].i2c_address,
                             static_cast<int>(drives[i]->firmware().mode()));
        }
      });
      return out;
    }
    if (cmd == "quit") return "ok bye";
    if (cmd == "time") return fmt::format("ok time {:.6f} s", robot.clock().now_s());
    if (cmd == "modules") {
      std::string out = "ok modules";
      for (auto a : robot.addresses()) out += fmt::format(" 0x{:02X}", a);
      return out;
    }
    if (cmd == "robot") {
      expect_args(w, 1, "robot");
      Eigen::Vector3d com;
      robot.with_world([&](RobotWorld& world, std::vector<ModuleJointDrive*>&) { com = world.centre_of_mass_m(); });
      return fmt::format("ok robot centre_of_mass {:.6f} {:.6f} {:.6f} m", com.x(), com.y(), com.z());
    }
    throw Error(fmt::format("'{}' is not available with --robot (commands: robot, modes, time, modules, quit)", cmd));
  }

  std::string dispatch(const std::vector<std::string>& w) {
    const std::string& cmd = w[0];
    if (target_.robot) return dispatch_robot(w);
    SimulatedBench& bench = *target_.bench;
    if (cmd == "help") {
      return "ok commands: inertia ADDR KG_M2 | bar ADDR NM|off | obstacle ADDR DEG|off | push ADDR NEWTON | "
             "angle ADDR | reset ADDR | modes | time | modules | stats | quit";
    }
    if (cmd == "modes") {
      // Ground truth without a bus transaction: reading it does not feed a watchdog.
      expect_args(w, 1, "modes");
      std::string out = "ok modes";
      for (auto a : bench.addresses()) {
        int mode = 0;
        bench.with_module(a, [&](SimulatedModule& m) { mode = static_cast<int>(m.firmware().mode()); });
        out += fmt::format(" 0x{:02X} {}", a, mode);
      }
      return out;
    }
    if (cmd == "quit") return "ok bye";
    if (cmd == "time") {
      expect_args(w, 1, "time");
      return fmt::format("ok time {:.6f} s", bench.clock().now_s());
    }
    if (cmd == "modules") {
      std::string out = "ok modules";
      for (auto a : bench.addresses()) out += fmt::format(" 0x{:02X}", a);
      return out;
    }
    if (cmd == "stats") {
      const DeviceStats s = host_.stats();
      return fmt::format("ok stats frames {} crc_failures {} garbage_bytes {} replies_suppressed {} "
                         "bytes_corrupted {} client_hangups {}",
                         s.frames, s.crc_failures, s.garbage_bytes, s.replies_suppressed, s.bytes_corrupted,
                         host_.client_hangups());
    }
    if (cmd == "inertia") {
      expect_args(w, 3, "inertia ADDR KG_M2");
      const auto a = parse_i2c_address(w[1], w[0]);
      const double j = parse_number(w[2], kInertiaRange);
      bench.with_module(a, [&](SimulatedModule& m) { m.plant().set_load_inertia_kg_m2(j); });
      return fmt::format("ok inertia 0x{:02X} {:.6g} kg m^2", a, j);
    }
    if (cmd == "bar") {
      expect_args(w, 3, "bar ADDR NM|off");
      const auto a = parse_i2c_address(w[1], w[0]);
      if (w[2] == "off") {
        bench.with_module(a, [&](SimulatedModule& m) { m.plant().remove_bar(); });
        return fmt::format("ok bar 0x{:02X} off", a);
      }
      const double amplitude = parse_number(w[2], kBarRange);
      bench.with_module(a, [&](SimulatedModule& m) { m.plant().set_gravity_torque_amplitude_Nm(amplitude); });
      return fmt::format("ok bar 0x{:02X} {:.6g} N m", a, amplitude);
    }
    if (cmd == "obstacle") {
      expect_args(w, 3, "obstacle ADDR DEG|off");
      const auto a = parse_i2c_address(w[1], w[0]);
      if (w[2] == "off") {
        bench.with_module(a, [&](SimulatedModule& m) { m.plant().remove_obstacle(); });
        return fmt::format("ok obstacle 0x{:02X} off", a);
      }
      const double deg = parse_number(w[2], kObstacleRange);
      std::string side;
      bench.with_module(a, [&](SimulatedModule& m) {
        // The stop is placed on the side of the output where it is: below the present
        // angle it blocks decreasing motion, above it increasing motion.
        Obstacle o;
        o.angle_rad = deg / kDegPerRad;
        o.blocks = o.angle_rad <= m.plant().output_angle_rad() ? Obstacle::Blocks::Decreasing
                                                               : Obstacle::Blocks::Increasing;
        side = o.blocks == Obstacle::Blocks::Decreasing ? "below" : "above";
        m.plant().set_obstacle(o);
      });
      return fmt::format("ok obstacle 0x{:02X} {:.6g} deg ({} the output)", a, deg, side);
    }
    if (cmd == "push") {
      expect_args(w, 3, "push ADDR NEWTON");
      const auto a = parse_i2c_address(w[1], w[0]);
      const double force = parse_number(w[2], kPushRange);
      double torque = 0.0;
      bench.with_module(a, [&](SimulatedModule& m) {
        const auto& bar = m.plant().load().bar_load();
        const double rod = bar ? bar->rod_length_m : BarLoad{}.rod_length_m;
        torque = force * rod;
        m.plant().set_external_torque_Nm(torque);
      });
      return fmt::format("ok push 0x{:02X} {:.6g} N ({:.6g} N m on the output)", a, force, torque);
    }
    if (cmd == "angle") {
      expect_args(w, 2, "angle ADDR");
      const auto a = parse_i2c_address(w[1], w[0]);
      double angle = 0.0;
      bench.with_module(a, [&](SimulatedModule& m) { angle = m.plant().output_angle_rad(); });
      return fmt::format("ok angle 0x{:02X} {:.6f} rad {:.4f} deg", a, angle, angle * kDegPerRad);
    }
    if (cmd == "reset") {
      expect_args(w, 2, "reset ADDR");
      const auto a = parse_i2c_address(w[1], w[0]);
      bench.with_module(a, [&](SimulatedModule& m) { m.power_cycle(); });
      return fmt::format("ok reset 0x{:02X}", a);
    }
    throw Error(fmt::format("unknown command '{}' (try: help)", cmd));
  }

  SimTarget& target_;
  const PtyDeviceHost& host_;
};

// The control channel's limits. A command is a few words: a longer line is refused
// (not echoed back). A client that does not read its replies is dropped once this many
// bytes wait for it, so that it can neither hold the channel nor grow this process.
constexpr std::size_t kMaxControlLine = 4096;
constexpr std::size_t kMaxUnreadReplies = 64 * 1024;

// A connection of the control channel (stdin or a socket client), served on its own:
// non-blocking, its own input buffer and its own queue of replies, so that a silent
// client or one that does not read cannot hold up another.
struct ControlPeer {
  int fd{-1};
  int out_fd{-1};
  std::string pending;   // bytes of the line being received
  bool discarding{false};  // inside a line already refused for its length
  std::string outbox;    // replies not yet taken by the client
  bool is_stdin{false};
  bool input_ended{false};  // end of input: closed once its replies are taken
  bool closing{false};   // an error, or too many unread replies: closed now
};

// Queues one reply; a socket peer whose unread replies exceed the bound is dropped.
void queue_reply(ControlPeer& p, const std::string& line) {
  if (p.is_stdin) {
    // Standard output is the person's terminal or a log: written as before, blocking.
    std::string s = line + "\n";
    for (std::size_t done = 0; done < s.size();) {
      const ssize_t n = ::write(p.out_fd, s.data() + done, s.size() - done);
      if (n <= 0) return;
      done += static_cast<std::size_t>(n);
    }
    return;
  }
  p.outbox += line;
  p.outbox += '\n';
  if (p.outbox.size() > kMaxUnreadReplies) {
    fmt::print(stderr, "dofbox-sim: control client dropped: {} bytes of replies unread\n", p.outbox.size());
    p.outbox.clear();
    p.closing = true;
  }
}

// Sends what the socket takes now, without waiting.
void flush_replies(ControlPeer& p) {
  while (!p.outbox.empty()) {
    const ssize_t n = ::send(p.fd, p.outbox.data(), p.outbox.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      p.outbox.erase(0, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
    p.closing = true;  // the client went away
    p.outbox.clear();
    return;
  }
}

int open_control_socket(const std::string& path) {
  sockaddr_un addr{};
  if (path.size() >= sizeof(addr.sun_path)) {
    throw RangeError(fmt::format("--control {}: path longer than {} bytes", path, sizeof(addr.sun_path) - 1));
  }
  std::error_code ec;
  if (fs::is_socket(fs::symlink_status(path, ec))) fs::remove(path, ec);  // stale socket of a killed run
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) throw Error(fmt::format("socket: {}", std::strerror(errno)));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, SOMAXCONN) != 0) {
    const int e = errno;
    ::close(fd);
    throw Error(fmt::format("--control {}: {}", path, std::strerror(e)));
  }
  return fd;
}

// The stable symlink to the pseudo-terminal; removed at exit if it still points there.
class PortLink {
 public:
  PortLink(std::string link, const std::string& target) : link_(std::move(link)), target_(target) {
    std::error_code ec;
    const auto st = fs::symlink_status(link_, ec);
    if (fs::is_symlink(st)) {
      fs::remove(link_);  // a link left by an earlier (killed) run
    } else if (fs::exists(st)) {
      throw Error(fmt::format("--link {}: exists and is not a symbolic link; not replacing it", link_));
    }
    fs::create_symlink(target_, link_);
  }
  ~PortLink() {
    std::error_code ec;
    if (fs::is_symlink(fs::symlink_status(link_, ec)) && fs::read_symlink(link_, ec) == target_) {
      fs::remove(link_, ec);
    }
  }
  PortLink(const PortLink&) = delete;
  PortLink& operator=(const PortLink&) = delete;

 private:
  std::string link_;
  fs::path target_;
};

int serve(const SimOptions& o) {
  auto codec = make_codec(o.dialect);
  SimTarget target = make_target(o);
  PtyDeviceHostOptions host_options;
  host_options.pace = o.pace;
  host_options.baud = codec->serial_format().baud;  // the USB-I2C: 19200
  host_options.device.adapter.firmware = o.firmware;
  PtyDeviceHost host(*codec, target.target(), make_faults(o), host_options);

  std::optional<PortLink> link;
  if (!o.link.empty()) link.emplace(o.link, host.port());
  int listen_fd = -1;
  if (!o.control.empty()) listen_fd = open_control_socket(o.control);

  const std::vector<std::uint8_t> addresses =
      target.robot ? target.robot->addresses() : target.bench->addresses();
  fmt::print("dofbox-sim: serving {} modules{} on {}\n", addresses.size(),
             target.robot ? " of the simulated robot " + o.robot : std::string(), host.port());
  if (!o.link.empty()) fmt::print("dofbox-sim: linked as {}\n", o.link);
  if (listen_fd >= 0) fmt::print("dofbox-sim: control socket {}\n", o.control);
  fmt::print("dofbox-sim: dialect {}, {}, speed {}x, modules at 0x{:02X}..0x{:02X}, seed {}\n", codec->name(),
             o.pace ? fmt::format("paced at {} baud / 100 kHz I2C", host_options.baud) : "unpaced", o.speed, addresses.front(),
             addresses.back(), o.seed);
  std::fflush(stdout);

  Controller controller(target, host);
  std::vector<ControlPeer> peers;
  if (o.stdin_commands) peers.push_back(ControlPeer{STDIN_FILENO, STDOUT_FILENO, {}, false, {}, true, false, false});
  bool quit = false;
  int status = 0;
  // Runs the complete lines of a peer's input; refuses an over-long line once.
  auto take_lines = [&](ControlPeer& p) {
    for (std::size_t nl; (nl = p.pending.find('\n')) != std::string::npos;) {
      if (p.discarding) {
        p.discarding = false;
        p.pending.erase(0, nl + 1);
        continue;
      }
      std::string line = p.pending.substr(0, nl);
      p.pending.erase(0, nl + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.size() > kMaxControlLine) {
        queue_reply(p, fmt::format("error: command line of {} bytes refused (at most {})", line.size(),
                                   kMaxControlLine));
        continue;
      }
      const CommandResult r = controller.run(line);
      queue_reply(p, r.reply);
      if (p.is_stdin) std::fflush(stdout);
      quit = quit || r.quit;
    }
    if (!p.discarding && p.pending.size() > kMaxControlLine) {
      queue_reply(p, fmt::format("error: command line longer than {} bytes refused", kMaxControlLine));
      p.discarding = true;
    }
    if (p.discarding) p.pending.clear();
  };
  while (!quit && !interrupt_requested()) {
    if (host.hung_up()) {
      fmt::print(stderr, "dofbox-sim: the line was hung up (hang-up fault after {} frames); exiting\n",
                 o.hang_up_after);
      break;
    }
    std::vector<pollfd> fds;
    for (const auto& p : peers) {
      fds.push_back({p.fd, static_cast<short>((p.input_ended ? 0 : POLLIN) | (p.outbox.empty() ? 0 : POLLOUT)), 0});
    }
    if (listen_fd >= 0) fds.push_back({listen_fd, POLLIN, 0});
    const int rc = ::poll(fds.data(), fds.size(), 100);
    // Keep the modules near the present while idle, so one late transaction never has
    // to simulate a long pause at once.
    target.catch_up();
    if (rc < 0) {
      if (errno == EINTR) continue;
      fmt::print(stderr, "dofbox-sim: poll: {}\n", std::strerror(errno));
      status = 1;
      break;
    }
    const std::size_t served = peers.size();
    for (std::size_t i = 0; i < served; ++i) {
      ControlPeer& p = peers[i];
      if (fds[i].revents & (POLLOUT | POLLERR)) flush_replies(p);
      if ((fds[i].revents & POLLHUP) && p.input_ended) p.closing = true;
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR)) || p.closing) continue;
      char buf[4096];
      const ssize_t n = ::read(p.fd, buf, sizeof buf);
      if (n < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) continue;
      if (n == 0) {
        p.input_ended = true;  // EOF on stdin: keep serving the port
        continue;
      }
      if (n < 0) {
        p.closing = true;
        continue;
      }
      p.pending.append(buf, static_cast<std::size_t>(n));
      take_lines(p);
      flush_replies(p);
    }
    if (listen_fd >= 0 && (fds.back().revents & POLLIN)) {
      for (;;) {
        const int client = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
        if (client < 0) break;
        peers.push_back(ControlPeer{client, client, {}, false, {}, false, false, false});
      }
    }
    for (std::size_t i = peers.size(); i-- > 0;) {
      if (!peers[i].closing && !(peers[i].input_ended && peers[i].outbox.empty())) continue;
      if (!peers[i].is_stdin) ::close(peers[i].fd);
      peers.erase(peers.begin() + static_cast<long>(i));
    }
  }
  for (const auto& p : peers) {
    if (!p.is_stdin) ::close(p.fd);
  }
  if (listen_fd >= 0) {
    ::close(listen_fd);
    std::error_code ec;
    fs::remove(o.control, ec);
  }
  const DeviceStats s = host.stats();
  fmt::print(stderr, "dofbox-sim: stopped{}: {} frames, {} CRC failures, {} garbage bytes, {} replies suppressed\n",
             interrupt_requested() ? " by a signal" : "", s.frames, s.crc_failures, s.garbage_bytes,
             s.replies_suppressed);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dofbox-sim: simulated DOF BOX II modules behind an emulated I2C-RS232 translator on a "
               "pseudo-terminal. Prints the port on the first line; fixture commands on stdin or --control "
               "(docs/protocol.md, \"dofbox-sim\").",
               "dofbox-sim"};
  app.set_version_flag("--version", std::string("dofbox-sim ") + kVersion);
  one_line_usage_errors(app, "dofbox-sim");
  SimOptions o;
  app.add_option("--robot", o.robot,
                 shipped_or_file_help("serve this simulated robot instead of single modules", "robots"))
      ->transform(shipped_or_file("robots"));
  app.add_option("--modules", o.modules, "number of modules, at I2C 0x10 upwards (1..16)")
      ->check(integer_in_range(1, 16))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "module i is drawn with seed + i")->check(seed_range())->capture_default_str();
  app.add_option("--dialect", o.dialect, dialect_choices_text() + " (Devantech adapters emulated)")
      ->check(dialect_check())
      ->capture_default_str();
  app.add_option("--firmware", o.firmware,
                 "usb-iss / usb-i2c: firmware the emulated adapter reports (USB-ISS before 5: no I2C_TEST; "
                 "default 8 / 6)")
      ->check(integer_in_range(0, 255));
  app.add_flag("--pace,!--no-pace", o.pace, "hold replies back as 115200 baud and 100 kHz I2C would (default on)");
  app.add_option("--speed", o.speed, "the modules' time runs this many times as fast as real time")
      ->check(in_range(0.01, 1000.0))
      ->capture_default_str();
  app.add_option("--link", o.link, "make a symbolic link PATH -> the pseudo-terminal (removed at exit)")
      ->check(non_empty("a path"));
  app.add_option("--control", o.control, "also accept fixture commands on a Unix-domain socket at PATH")
      ->check(non_empty("a path"));
  app.add_flag("!--no-stdin", o.stdin_commands, "do not read fixture commands from stdin");
  auto* faults = "Faults (FaultPlan)";
  app.add_option("--corrupt-rate", o.corrupt_rate, "per reply byte: probability of one flipped bit")
      ->check(in_range(0.0, 1.0))
      ->group(faults);
  app.add_option("--corrupt-request-rate", o.corrupt_request_rate, "per received byte: probability of a flipped bit")
      ->check(in_range(0.0, 1.0))
      ->group(faults);
  app.add_option("--drop-every", o.drop_every, "replies N, 2N, 3N ... are not sent")->check(integer_in_range(0, 1000000000))->group(faults);
  app.add_option("--silent-after", o.silent_after, "frames after the N-th are neither run nor answered")
      ->check(integer_in_range(0, 1000000000))
      ->group(faults);
  app.add_option("--nack-address", o.nack_address, "this I2C address never acknowledges (absent)")
      ->check(i2c_address_check())
      ->group(faults);
  app.add_option("--hang-up-after", o.hang_up_after, "hang up the line after answering the N-th frame")
      ->check(integer_in_range(0, 1000000000))
      ->group(faults);
  app.add_option("--reset-after", o.reset_after, "the module of the N-th frame resets after it")->check(integer_in_range(0, 1000000000))->group(faults);
  app.add_option("--fault-seed", o.fault_seed, "seed of the corruption faults")
      ->check(seed_range())
      ->group(faults)
      ->capture_default_str();
  if (auto code = parse_command_line(app, argc, argv)) return *code;

  install_interrupt_handlers();
  ::signal(SIGPIPE, SIG_IGN);
  try {
    return serve(o);
  } catch (const std::exception& e) {
    fmt::print(stderr, "dofbox-sim: error: {}\n", e.what());
    return 1;
  }
}

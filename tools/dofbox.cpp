// dofbox: the bench tool a student runs first. Finds the modules, reads and writes
// registers by name in SI units (range-checked through the register map: a bad value
// is refused before anything is sent), shows a live table, sets the PD gains, stops
// every motor. `--port` picks a real translator (or a dofbox-sim link); without it the
// built-in simulated bench answers.
//
// Safety: Ctrl-C, SIGTERM and every fatal error turn every motor off before exit;
// position setpoints beyond +/-90 deg (and the module's position_min/max) and PWM
// beyond the module's pwm_limit are refused; a command that enables a motor arms the
// module's watchdog first (--watchdog-ms, default 500), so a motor never runs on
// after the program that started it went away.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dofbox/lab/bench_connection.hpp"
#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/dialect_identification.hpp"
#include "dofbox/bus/i2c_address.hpp"
#include "dofbox/bus/i2c_dev_transport.hpp"
#include "dofbox/base/errors.hpp"
#include "dofbox/base/version.hpp"
#include "dofbox/lab/cli_checks.hpp"
#include "dofbox/lab/module_limits.hpp"
#include "dofbox/lab/register_values.hpp"
#include "dofbox/module/fixed_point_pid.hpp"
#include "dofbox/base/interrupt.hpp"
#include "dofbox/bus/module_bus.hpp"
#include "dofbox/bus/module_commands.hpp"
#include "dofbox/bus/wire_time.hpp"
#include "dofbox/dashboard/dashboard.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/module/register_map.hpp"

using namespace dofbox;

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr int kExitError = kExitFailure;
constexpr int kExitBadInput = kExitUsage;

struct GlobalOptions {
  std::string port;
  std::string dialect{"checked"};
  std::uint64_t seed{1};
  int modules{6};
  double timeout_ms{50.0};
  int retries{2};
  bool force_port{false};
  std::string address{"0x10"};
  std::optional<double> watchdog_ms;  // unset: 500 for commands that enable a motor
};
constexpr double kDefaultWatchdogMs = 500.0;


/// One connected bench, plus what the safety paths need to know.
class Session {
 public:
  explicit Session(const GlobalOptions& g) : g_(g), bench_(bench_options(g)) {}

  ModuleBus& bus() { return bench_.bus(); }
  BenchConnection& bench() { return bench_; }
  const RegisterMap& map() { return bench_.bus().map(); }
  void touched(std::uint8_t a) { touched_.insert(a); }
  void touched(const std::vector<std::uint8_t>& as) { touched_.insert(as.begin(), as.end()); }
  std::string where() const {
    return bench_.simulated() ? fmt::format("the simulated bench ({})", bench_.port()) : bench_.port();
  }

  std::vector<std::uint8_t> scan() {
    auto found = bus().scan();
    touched(found);
    return found;
  }

  /// Arms the watchdog of `a` when the command enables a motor (default 500 ms) or
  /// when --watchdog-ms was given.
  void arm_watchdog(std::uint8_t a, bool enables_motor) {
    if (!g_.watchdog_ms && !enables_motor) return;
    const double ms = g_.watchdog_ms.value_or(kDefaultWatchdogMs);
    const RegisterInfo& w = map().at("watchdog_timeout");
    const std::int64_t raw = w.from_si(ms / 1000.0);
    bus().set_raw(a, "watchdog_timeout", raw);
    if (raw == 0) {
      fmt::print("module 0x{:02X}: watchdog off (--watchdog-ms 0): the motor runs until told otherwise\n", a);
    } else {
      fmt::print("module 0x{:02X}: watchdog {} ms: the motor stops when no bus transaction reached the module for "
                 "that long\n", a, raw);
    }
  }

  /// Every motor off: the modules this run talked to, and the kit's six.
  void stop_motors(const char* why) noexcept {
    try {
      std::set<std::uint8_t> all = touched_;
      for (int i = 0; i < kKitModules; ++i) all.insert(static_cast<std::uint8_t>(kFirstModuleAddress + i));
      const std::vector<std::uint8_t> list(all.begin(), all.end());
      const std::size_t unconfirmed = bus().stop_all(list);
      if (unconfirmed == 0) {
        fmt::print(stderr, "dofbox: {}: every motor off\n", why);
      } else {
        fmt::print(stderr, "dofbox: {}: motor off sent to {} modules, {} did not confirm (absent or line down)\n",
                   why, list.size(), unconfirmed);
      }
    } catch (...) {
    }
  }

  static BenchOptions bench_options(const GlobalOptions& g) {
    BenchOptions b;
    b.port = g.port;
    b.dialect = g.dialect;
    b.seed = g.seed;
    b.simulated_modules = g.modules;
    b.timeout_ms = g.timeout_ms;
    b.retries = g.retries;
    b.force_port = g.force_port;
    return b;
  }

 private:
  const GlobalOptions& g_;
  BenchConnection bench_;
  std::set<std::uint8_t> touched_;
};

// ---- commands ----

int cmd_scan(Session& s) {
  const auto found = s.scan();
  if (s.bench().adapter().dialect != "checked") fmt::print("adapter: {}\n", s.bench().adapter().description);
  for (auto a : found) {
    const auto version = s.bus().get_raw(a, "firmware_version");
    fmt::print("0x{:02X}  DOF BOX II module, firmware {}\n", a, version);
  }
  if (found.empty()) {
    fmt::print(stderr, "dofbox: no module answered on {} (power? cable? I2C address?)\n", s.where());
    return kExitError;
  }
  fmt::print("{} module{} on {}\n", found.size(), found.size() == 1 ? "" : "s", s.where());
  return 0;
}

int cmd_get(Session& s, std::uint8_t a, const std::string& name) {
  s.touched(a);
  const RegisterInfo& r = s.map().at(name);
  const auto raw = s.bus().get_raw(a, name);
  fmt::print("module 0x{:02X} {}: {}\n", a, r.name, value_text(r, raw));
  return 0;
}

int cmd_set(Session& s, std::uint8_t a, const RegisterInfo& r, std::int64_t raw) {
  s.touched(a);
  // The module's own limits, tighter than the register's.
  if (auto refusal = module_limit_refusal(s.bus(), a, r, raw, "the module")) throw RangeError(*refusal);
  if (r.name == "mode" && raw != 0) s.arm_watchdog(a, true);
  s.bus().set_raw(a, r.name, raw);
  std::string line = fmt::format("module 0x{:02X} {} <- {}", a, r.name, value_text(r, raw));
  if (r.readable()) line += fmt::format("; read back {}", value_text(r, s.bus().get_raw(a, r.name)));
  fmt::print("{}\n", line);
  return 0;
}

int cmd_dump(Session& s, std::uint8_t a) {
  s.touched(a);
  fmt::print("module 0x{:02X} on {}\n", a, s.where());
  for (const auto& [r, raw] : s.bus().dump(a)) fmt::print("  {:<18} {}\n", r->name, value_text(*r, raw));
  return 0;
}

int cmd_monitor(Session& s, double rate_hz, long count) {
  const auto found = s.scan();
  if (found.empty()) {
    fmt::print(stderr, "dofbox: no module answered on {}\n", s.where());
    return kExitError;
  }
  for (auto a : found) s.arm_watchdog(a, false);
  const RegisterMap& map = s.map();
  const RegisterInfo* enc = &map.at("encoder_position");
  const RegisterInfo* pot = &map.at("potentiometer");
  const RegisterInfo* cur = &map.at("motor_current");
  const RegisterInfo* pwm = &map.at("applied_pwm");
  std::vector<CycleRead> reads;
  for (auto a : found) {
    for (const RegisterInfo* r : {enc, pot, cur, pwm}) reads.push_back({a, r});
  }
  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  const double period = 1.0 / rate_hz;
  Clock& clock = s.bench().clock();
  // Refreshes are paced by deadlines (start + i period), not by a sleep after each, so
  // the bus time does not add to the period; what the bus cannot deliver shows as the
  // achieved rate, and a warning names the wire time per refresh.
  const double start_s = clock.now_s();
  const double i2c_per_refresh_s = static_cast<double>(reads.size()) * i2c_time_s(i2c_read_bits(2));
  double bus_s = 0.0;
  bool warned = false;
  for (long i = 0; count <= 0 || i < count; ++i) {
    check_interrupt();
    const double refresh_s = clock.now_s();
    const auto values = s.bus().cycle({}, reads);
    bus_s += clock.now_s() - refresh_s;
    // Refreshes begun per second so far (the first one is the start).
    const double elapsed_s = refresh_s - start_s;
    const double achieved_hz = i > 0 && elapsed_s > 0.0 ? static_cast<double>(i) / elapsed_s : rate_hz;
    const double bus_per_refresh_s = bus_s / static_cast<double>(i + 1);
    std::string out;
    if (tty) out += "\x1b[H\x1b[J";
    out += fmt::format("t = {:.3f} s   {}   ({} Hz requested, {:.1f} Hz achieved{}, Ctrl-C to stop)\n",
                       clock.now_s(), s.where(), rate_hz, achieved_hz,
                       count > 0 ? fmt::format(", {}/{}", i + 1, count) : "");
    out += fmt::format("{:<6} {:>12} {:>12} {:>10} {:>6}\n", "module", "encoder/deg", "pot/deg", "current/A", "pwm");
    for (std::size_t m = 0; m < found.size(); ++m) {
      const std::int64_t* v = &values[4 * m];
      out += fmt::format("0x{:02X}   {:>12.2f} {:>12.2f} {:>10.3f} {:>6}\n", found[m], enc->to_si(v[0]) * kDegPerRad,
                         pot->to_si(v[1]) * kDegPerRad, cur->to_si(v[2]), v[3]);
    }
    std::fputs(out.c_str(), stdout);
    std::fflush(stdout);
    // Judged once a second of refreshes is in: one slow start is no trend.
    if (!warned && i >= 5 && elapsed_s >= 1.0 && achieved_hz < 0.9 * rate_hz) {
      warned = true;
      fmt::print(stderr,
                 "dofbox monitor: warning: {:.1f} Hz achieved of {} Hz requested: each refresh reads {} registers "
                 "of {} module(s), {:.1f} ms on the bus per refresh ({:.1f} ms of it I2C at 100 kHz), so at most "
                 "about {:.0f} Hz; ask for less (--rate) or fewer modules\n",
                 achieved_hz, rate_hz, reads.size(), found.size(), bus_per_refresh_s * 1e3, i2c_per_refresh_s * 1e3,
                 bus_per_refresh_s > 0.0 ? 1.0 / bus_per_refresh_s : rate_hz);
    }
    if (count > 0 && i + 1 >= count) break;
    const double next_s = start_s + static_cast<double>(i + 1) * period;
    const double now_s = clock.now_s();
    if (next_s > now_s) clock.sleep_for(next_s - now_s);
    if (s.bench().simulated() && tty) WallClock().sleep_for(period);  // readable live view
  }
  return 0;
}

struct GainArgs {
  std::int64_t kp{}, kp_div{}, kd{}, kd_div{};
};

int cmd_gains(Session& s, std::uint8_t a, const GainArgs& g) {
  s.touched(a);
  // The PD law the user typed; the integral part stays as the module has it.
  PidGains typed;
  typed.KP = static_cast<std::uint16_t>(g.kp);
  typed.KpDivPos = static_cast<std::uint8_t>(g.kp_div);
  typed.KD = static_cast<std::uint16_t>(g.kd);
  typed.KdDivPos = static_cast<std::uint8_t>(g.kd_div);
  typed.KI = static_cast<std::uint16_t>(s.bus().get_raw(a, "KI"));
  typed.KiDivPos = static_cast<std::uint8_t>(s.bus().get_raw(a, "KiDivPos"));
  program_gains(s.bus(), a, typed);
  PidGains back;
  back.KP = static_cast<std::uint16_t>(s.bus().get_raw(a, "KP"));
  back.KpDivPos = static_cast<std::uint8_t>(s.bus().get_raw(a, "KpDivPos"));
  back.KD = static_cast<std::uint16_t>(s.bus().get_raw(a, "KD"));
  back.KdDivPos = static_cast<std::uint8_t>(s.bus().get_raw(a, "KdDivPos"));
  back.KI = static_cast<std::uint16_t>(s.bus().get_raw(a, "KI"));
  back.KiDivPos = static_cast<std::uint8_t>(s.bus().get_raw(a, "KiDivPos"));
  const ModuleParameters nominal = nominal_module_parameters();
  const ContinuousPid c = continuous_equivalent(back, nominal.tick_period_s());
  const double rad_per_count = s.map().at("encoder_position").scale;
  fmt::print("module 0x{:02X} gains (read back): KP {} KpDivPos {} KD {} KdDivPos {} KI {} KiDivPos {}\n", a,
             back.KP, back.KpDivPos, back.KD, back.KdDivPos, back.KI, back.KiDivPos);
  fmt::print("  continuous equivalent (h = {:.4g} ms): Kp = {:.6g} PWM/count = {:.6g} PWM/rad, Td = {:.6g} s",
             1e3 * nominal.tick_period_s(), c.Kp, c.Kp / rad_per_count, c.Td_s);
  if (std::isfinite(c.Ti_s)) fmt::print(", Ti = {:.6g} s", c.Ti_s);
  fmt::print("\n");
  const bool same = back.KP == g.kp && back.KpDivPos == g.kp_div && back.KD == g.kd && back.KdDivPos == g.kd_div;
  if (!same) {
    fmt::print(stderr, "dofbox: the module holds other gains than were written\n");
    return kExitError;
  }
  return 0;
}

int cmd_stop(Session& s) {
  const auto found = s.scan();
  if (found.empty()) {
    fmt::print(stderr, "dofbox: no module answered on {}\n", s.where());
    return kExitError;
  }
  const std::size_t unconfirmed = s.bus().stop_all(found);
  if (unconfirmed > 0) {
    fmt::print(stderr, "dofbox: {} of {} modules did not confirm motor off\n", unconfirmed, found.size());
    return kExitError;
  }
  fmt::print("motors off on {} modules:", found.size());
  for (auto a : found) fmt::print(" 0x{:02X}", a);
  fmt::print("\n");
  return 0;
}

int cmd_registers(bool markdown) {
  const RegisterMap& map = RegisterMap::shipped();
  if (markdown) {
    fmt::print("{}", map.markdown_table());
    return 0;
  }
  for (const auto& r : map.registers()) {
    fmt::print("0x{:02X} {:<18} {:>2}-bit {:<3} {:<2} {}\n", r.address, r.name, r.width_bits, r.is_signed ? "s" : "u",
               to_string(r.access), limits_text(r));
  }
  return 0;
}

/// Tries every known dialect on the port with reads only; 0 when one answered.
int cmd_identify(const GlobalOptions& g, bool dialect_given) {
  std::vector<std::string> dialects = identification_candidates();
  if (dialect_given && std::find(dialects.begin(), dialects.end(), g.dialect) == dialects.end()) {
    dialects.insert(dialects.begin(), g.dialect);
  }
  IdentifyOptions options;
  options.timeout_ms = std::max(g.timeout_ms, 200.0);
  options.force_port = g.force_port;
  fmt::print("identify {}: {} dialects, {} ms per answer; adapter commands and reads only, nothing is written to a "
             "module\n",
             g.port, dialects.size(), options.timeout_ms);
  std::fflush(stdout);
  const std::vector<DialectTrial> trials = identify_dialects(g.port, dialects, options);
  constexpr std::size_t kShownExchanges = 4;
  std::vector<std::string> answered;
  for (const DialectTrial& t : trials) {
    fmt::print("\n{}: {}: {}\n", t.dialect, to_string(t.outcome), t.finding);
    for (std::size_t i = 0; i < t.exchanges.size() && i < kShownExchanges; ++i) {
      const WireExchange& x = t.exchanges[i];
      fmt::print("  {}: sent {:02X}, received {}\n", x.what, fmt::join(x.sent, " "),
                 x.received.empty() ? std::string("nothing") : fmt::format("{:02X}", fmt::join(x.received, " ")));
    }
    if (t.exchanges.size() > kShownExchanges) {
      fmt::print("  ... and {} more exchanges\n", t.exchanges.size() - kShownExchanges);
    }
    if (t.outcome == DialectTrial::Outcome::answered) answered.push_back(t.dialect);
  }
  if (!answered.empty()) {
    fmt::print("\nresult: the box on {} speaks {}: give every program --port {} --dialect {}\n", g.port,
               fmt::join(answered, " and "), g.port, answered.front());
    return 0;
  }
  const bool anything = std::any_of(trials.begin(), trials.end(),
                                    [](const DialectTrial& t) { return t.outcome != DialectTrial::Outcome::silent; });
  fmt::print("\nresult: no known dialect answered on {}. What to try next:\n", g.port);
  if (anything) {
    fmt::print("  - something answers, but in no dialect the toolkit knows (the bytes above): ask the teaching "
               "assistant for the course box's dialect file, or write one (docs/protocol.md, \"Describing a "
               "translator in a file\"), then: dofbox --port {} --dialect FILE identify\n",
               g.port);
    fmt::print("  - a wrong baud rate garbles every byte: the file's [line] baud must be the box's\n");
  } else {
    fmt::print("  - nothing answered at all: is the box powered, and is this its port? (ls -l /dev/serial/by-id/; "
               "unplug and replug, and see which port disappears)\n");
    fmt::print("  - the box may need its own dialect: ask the teaching assistant for its dialect file "
               "(docs/protocol.md, \"Describing a translator in a file\")\n");
  }
  fmt::print("  - no module powered on the I2C side still lets a translator answer: the dialect is found first, "
             "the modules second\n");
  return kExitError;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dofbox: the DOF BOX II bench tool. Without --port it talks to the built-in simulated bench.", "dofbox"};
  app.set_version_flag("--version", std::string("dofbox ") + kVersion);
  one_line_usage_errors(app, "dofbox");
  app.fallthrough();
  app.require_subcommand(1);
  GlobalOptions g;
  app.add_option("--port,-p", g.port, "serial port of the translator (/dev/ttyUSB0, COM3, a dofbox-sim link) or a Linux I2C bus (/dev/i2c-1)")
      ->check(non_empty("a serial port"));
  app.add_option("--dialect", g.dialect, dialect_choices_text())
      ->check(dialect_check())
      ->capture_default_str();
  app.add_option("--address,-a", g.address, "I2C address of the module (get, set, dump, gains), 0x08..0x77")
      ->check(i2c_address_check())
      ->capture_default_str();
  app.add_option("--seed", g.seed, "simulated bench: module i drawn with seed + i")->check(seed_range())->capture_default_str();
  app.add_option("--modules", g.modules, "simulated bench: number of modules")
      ->check(integer_in_range(1, 16))
      ->capture_default_str();
  app.add_option("--timeout-ms", g.timeout_ms, "per transaction attempt")
      ->check(in_range(1.0, 10000.0, "ms"))
      ->capture_default_str();
  app.add_option("--retries", g.retries, "extra attempts after a timeout or a bad reply")
      ->check(integer_in_range(0, 10))
      ->capture_default_str();
  app.add_flag("--force", g.force_port, "use the port even when another program holds it open (prints a warning)");
  const RegisterInfo& watchdog = RegisterMap::shipped().at("watchdog_timeout");
  app.add_option("--watchdog-ms", g.watchdog_ms,
                 "arm the module watchdog (ms, 0 = off); default 500 for commands that enable a motor")
      ->check(in_range(1e3 * watchdog.to_si(watchdog.min), 1e3 * watchdog.to_si(watchdog.max), "ms"));

  auto* identify = app.add_subcommand(
      "identify", "which dialect the box on --port speaks: tries each known one with reads only, shows the bytes");
  auto* scan = app.add_subcommand("scan", "list the modules on the bus");
  std::string reg_name;
  std::string value;
  bool raw_input = false;
  auto* get = app.add_subcommand("get", "read a register (raw and SI; degrees for rad registers)");
  get->add_option("REGISTER", reg_name, "register name (dofbox registers)")->required();
  auto* set = app.add_subcommand("set", "write a register, SI by default (30deg, 0.5rad, 250ms), range-checked");
  set->add_option("REGISTER", reg_name, "register name")->required();
  set->add_option("VALUE", value, "value in SI units (or raw with --raw); units deg, ms, mA accepted")->required();
  set->add_flag("--raw", raw_input, "VALUE is a raw register value");
  auto* dump = app.add_subcommand("dump", "read every register of a module");
  double rate_hz = 10.0;
  long count = 0;
  auto* monitor = app.add_subcommand("monitor", "live table of every module: encoder, potentiometer, current, PWM");
  monitor->add_option("--rate", rate_hz, "refreshes per second")->check(in_range(0.1, 200.0, "Hz"))->capture_default_str();
  monitor->add_option("--count", count, "stop after N refreshes (0: until Ctrl-C)")
      ->check(integer_in_range(0, 1000000000))
      ->capture_default_str();
  GainArgs gains_args;
  auto* gains = app.add_subcommand("gains", "write the PD gains, read them back, print the continuous Kp and Td");
  // Within the register map's limits (data/registers.toml), checked at parse time.
  const auto gain_range = [](const char* name) {
    const RegisterInfo& r = RegisterMap::shipped().at(name);
    return integer_in_range(r.min, r.max, "", std::string("register ") + name);
  };
  gains->add_option("--kp", gains_args.kp, "KP")->required()->check(gain_range("KP"));
  gains->add_option("--kp-div", gains_args.kp_div, "KpDivPos (right shift of the P term)")->required()->check(gain_range("KpDivPos"));
  gains->add_option("--kd", gains_args.kd, "KD")->required()->check(gain_range("KD"));
  gains->add_option("--kd-div", gains_args.kd_div, "KdDivPos (right shift of the D term)")->required()->check(gain_range("KdDivPos"));
  auto* stop = app.add_subcommand("stop", "every motor off");
  bool markdown = false;
  auto* registers = app.add_subcommand("registers", "list the register map");
  registers->add_flag("--markdown", markdown, "print the table of docs/registers.md");
  DashboardOptions dashboard_options;
  auto* dashboard = add_dashboard_command(app, dashboard_options);
  if (auto code = parse_command_line(app, argc, argv)) return *code;

  // Everything the user typed is checked before the bench is opened: nothing is sent
  // for a bad register name or value.
  std::uint8_t address = 0;
  const RegisterInfo* set_reg = nullptr;
  std::int64_t set_raw = 0;
  try {
    if (registers->parsed()) return cmd_registers(markdown);
    if (identify->parsed() && g.port.empty()) {
      throw RangeError("identify needs --port: the simulated bench speaks whatever --dialect says");
    }
    if (identify->parsed() && is_i2c_dev_port(g.port)) {
      throw RangeError(fmt::format("--port {} is a Linux I2C bus (i2c-dev): no translator, no dialect to identify; "
                                   "dofbox --port {} scan lists its modules",
                                   g.port, g.port));
    }
    address = parse_i2c_address(g.address, "--address");
    if (is_i2c_dev_port(g.port) && make_codec(g.dialect)->name() != "checked") {
      throw RangeError(fmt::format("--port {} is a Linux I2C bus (i2c-dev): it takes no --dialect (got {})", g.port,
                                   g.dialect));
    }
    const RegisterMap& map = RegisterMap::shipped();
    if (get->parsed()) {
      if (!map.at(reg_name).readable()) throw RangeError(fmt::format("register {} is write-only", reg_name));
    }
    if (set->parsed()) {
      set_reg = &map.at(reg_name);
      set_raw = checked_raw(*set_reg, value, raw_input);
    }
    if (gains->parsed()) {
      map.at("KP").check_raw(gains_args.kp);
      map.at("KpDivPos").check_raw(gains_args.kp_div);
      map.at("KD").check_raw(gains_args.kd);
      map.at("KdDivPos").check_raw(gains_args.kd_div);
    }
    if (g.watchdog_ms) (void)map.at("watchdog_timeout").from_si(*g.watchdog_ms / 1000.0);
  } catch (const Error& e) {
    fmt::print(stderr, "dofbox: error: {}\n", e.what());
    return kExitBadInput;
  }

  install_interrupt_handlers();
  if (dashboard->parsed()) {
    dashboard_options.watchdog_ms = g.watchdog_ms.value_or(kDefaultWatchdogMs);
    return run_dashboard(Session::bench_options(g), dashboard_options);
  }
  if (identify->parsed()) {
    try {
      return cmd_identify(g, app.get_option("--dialect")->count() > 0);
    } catch (const std::exception& e) {
      fmt::print(stderr, "dofbox: error: {}\n", e.what());
      return kExitError;
    }
  }
  std::optional<Session> session;
  try {
    session.emplace(g);
  } catch (const std::exception& e) {
    fmt::print(stderr, "dofbox: error: {}\n", e.what());
    return kExitError;
  }
  Session& s = *session;
  try {
    int rc = 0;
    if (scan->parsed()) rc = cmd_scan(s);
    if (get->parsed()) rc = cmd_get(s, address, reg_name);
    if (set->parsed()) rc = cmd_set(s, address, *set_reg, set_raw);
    if (dump->parsed()) rc = cmd_dump(s, address);
    if (monitor->parsed()) rc = cmd_monitor(s, rate_hz, count);
    if (gains->parsed()) rc = cmd_gains(s, address, gains_args);
    if (stop->parsed()) rc = cmd_stop(s);
    if (interrupt_requested()) {
      s.stop_motors("interrupted");
      return kExitInterrupted;
    }
    return rc;
  } catch (const Interrupted&) {
    s.stop_motors("interrupted (Ctrl-C / SIGTERM)");
    return kExitInterrupted;
  } catch (const RangeError& e) {
    // A value the module's limits refuse: nothing was sent.
    fmt::print(stderr, "dofbox: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dofbox: error: {}\n", e.what());
    s.stop_motors("after the error");
    return kExitError;
  }
}

#include "dofbox/lab/bench_operator.hpp"

#include <cerrno>
#include <cmath>
#include <istream>
#include <numbers>
#include <ostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/base/interrupt.hpp"
#include "dofbox/base/strict_number.hpp"
#include "dofbox/lab/keep_alive.hpp"

namespace dofbox {
namespace {

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace

double ruler_reading_sd_m(double resolution_m, double parallax_sd_m) {
  return std::sqrt(resolution_m * resolution_m / 12.0 + parallax_sd_m * parallax_sd_m);
}

// ---------------------------------------------------------------- PersonOperator

PersonOperator::PersonOperator(std::istream& in, std::ostream& out, bool assume_yes)
    : in_(in), out_(out), assume_yes_(assume_yes) {}

void PersonOperator::set_keep_alive(std::function<void()> tick, double period_s) {
  keep_alive_ = std::move(tick);
  keep_alive_period_s_ = period_s;
}

bool PersonOperator::read_line(std::string& line) {
  if (!keep_alive_) return static_cast<bool>(std::getline(in_, line));
  KeepAlive keep_alive(keep_alive_, keep_alive_period_s_);
  const bool read = static_cast<bool>(std::getline(in_, line));
  keep_alive.stop();  // the bus is this thread's again; a bus error of a tick is thrown here
  return read;
}

void PersonOperator::instruct(const std::string& text) { fmt::print(out_, "  * {}\n", text); out_.flush(); }

void PersonOperator::wait_for_operator(const std::string& what) {
  if (assume_yes_) return;
  fmt::print(out_, "    {} -- press Enter when done: ", what);
  out_.flush();
  std::string line;
  if (!read_line(line)) {
    check_interrupt();
    throw Error(fmt::format("end of input while asking for: {} (Enter)", what));
  }
}

void PersonOperator::set_bar_load(std::uint8_t address, double amplitude_Nm) {
  instruct(fmt::format("Module 0x{:02X}: slide the mass on the balanced bar to the {:.1f} N m mark.",
                       address, amplitude_Nm));
  wait_for_operator("Mass in place");
}

void PersonOperator::attach_inertia(std::uint8_t address, double inertia_kg_m2) {
  instruct(fmt::format("Module 0x{:02X}: pin the {:.2f} g m^2 load onto the output.", address,
                       inertia_kg_m2 * 1e3));
  wait_for_operator("Load pinned");
}

void PersonOperator::place_obstacle(std::uint8_t address, double angle_rad) {
  instruct(fmt::format("Module 0x{:02X}: place the obstacle under the bar at about {:.0f} deg.", address,
                       degrees(angle_rad)));
  wait_for_operator("Obstacle in place");
}

void PersonOperator::remove_obstacle(std::uint8_t address) {
  instruct(fmt::format("Module 0x{:02X}: remove the obstacle.", address));
  wait_for_operator("Obstacle removed");
}

void PersonOperator::push_rod_end(std::uint8_t address, double force_N) {
  if (force_N == 0.0) {
    instruct(fmt::format("Module 0x{:02X}: let go of the rod end.", address));
  } else {
    instruct(fmt::format("Module 0x{:02X}: push the rod end gently {} (about {:.1f} N) and hold it.",
                         address, force_N > 0 ? "upwards (+)" : "downwards (-)", std::abs(force_N)));
  }
  wait_for_operator("Done");
}

double PersonOperator::measure_rod_end_m(std::uint8_t address) {
  return 1e-3 * ask_number(fmt::format("Module 0x{:02X}: ruler reading at the rod end", address), "mm");
}

double PersonOperator::ask_number(const std::string& question, const std::string& unit) {
  for (;;) {
    fmt::print(out_, "    {} [{}]: ", question, unit);
    out_.flush();
    std::string line;
    if (!read_line(line)) {
      check_interrupt();
      throw Error(fmt::format("end of input while asking for: {} [{}]", question, unit));
    }
    check_interrupt();
    const StrictNumber number = parse_strict_number(trim_blanks(line));
    if (number.ok()) return number.value;
    fmt::print(out_, "    '{}' is {} in {}; please type it again.\n", line, number.problem, unit);
  }
}

// ---------------------------------------------------------------- SimulatedOperator

}  // namespace dofbox

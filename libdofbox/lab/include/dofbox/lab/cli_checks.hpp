#pragma once
// Command-line conventions shared by every program (ex01-ex11, dofbox, dofbox-sim):
// a value is checked in the unit the user typed, before anything runs, and a refused
// value is one line on stderr naming the option and its valid range:
//
//   ex01_reducer_efficiency: error: --range-deg: 600 is outside 10 .. 85 deg (--help lists the options)
//
// Exit codes: 0 done (also after --help / --version), 1 runtime failure, 2 bad command
// line (CLI11's own codes 104-114 never leak), 130 Ctrl-C.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "dofbox/base/strict_number.hpp"

#include "dofbox/bus/i2c_address.hpp"

namespace dofbox {

inline constexpr int kExitDone = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInterrupted = 130;

/// The largest --seed every program accepts (seeds are drawn as seed + module index).
inline constexpr std::uint64_t kMaxSeed = 4294967295ULL;

namespace cli_detail {
inline std::string number_text(double v) { return fmt::format("{:.6g}", v); }
inline std::string unit_suffix(const std::string& unit) { return unit.empty() ? std::string() : " " + unit; }
}  // namespace cli_detail

/// A number within [lo, hi] in `unit` (inclusive), e.g. in_range(10, 85, "deg").
inline CLI::Validator in_range(double lo, double hi, const std::string& unit = "") {
  const std::string range = cli_detail::number_text(lo) + " .. " + cli_detail::number_text(hi) + cli_detail::unit_suffix(unit);
  return CLI::Validator(
      [lo, hi, range](std::string& text) {
        const StrictNumber number = parse_strict_number(text);
        if (!number.ok()) return fmt::format("'{}' is {} ({})", text, number.problem, range);
        const double v = number.value;
        if (v < lo || v > hi) return fmt::format("{} is outside {}", text, range);
        return std::string();
      },
      "in " + range);
}

/// An integer within [lo, hi] (decimal, or 0x.. hex); refuses fractions and signs that
/// would wrap (e.g. -5 into an unsigned option).
/// `note`, when given, follows the range: "0 .. 32767 (register KP)".
inline CLI::Validator integer_in_range(std::int64_t lo, std::int64_t hi, const std::string& unit = "",
                                       const std::string& note = "") {
  const std::string range =
      fmt::format("{} .. {}{}{}", lo, hi, cli_detail::unit_suffix(unit), note.empty() ? "" : " (" + note + ")");
  return CLI::Validator(
      [lo, hi, range](std::string& text) {
        std::size_t used = 0;
        long long v = 0;
        try {
          v = std::stoll(text, &used, 0);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size()) return fmt::format("'{}' is not an integer ({})", text, range);
        if (v < lo || v > hi) return fmt::format("{} is outside {}", text, range);
        return std::string();
      },
      "integer in " + range);
}

/// A seed: an integer 0 .. kMaxSeed (a negative one would wrap to 2^64 - n).
inline CLI::Validator seed_range() {
  const std::string range = fmt::format("an integer 0 .. {}", kMaxSeed);
  return CLI::Validator(
      [range](std::string& text) {
        std::size_t used = 0;
        unsigned long long v = 0;
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        try {
          if (digits) v = std::stoull(text, &used, 10);
        } catch (const std::exception&) {
          used = 0;
        }
        if (!digits || used != text.size() || v > kMaxSeed) return fmt::format("'{}' is not a seed ({})", text, range);
        return std::string();
      },
      range);
}

/// An I2C device address as typed (0x08..0x77; parse_i2c_address's message on failure).
inline CLI::Validator i2c_address_check() {
  return CLI::Validator(
      [](std::string& text) {
        try {
          (void)parse_i2c_address(text, "address");
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      "0x08..0x77");
}

/// A non-empty text (an empty --out would silently mean the default).
inline CLI::Validator non_empty(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) {
        if (text.empty()) return fmt::format("empty; give {} or leave the option out", what);
        return std::string();
      },
      "non-empty");
}

/// A file that must exist: one named explicitly is never silently replaced by a default.
inline CLI::Validator existing_file() {
  return CLI::Validator(
      [](std::string& text) {
        if (text.empty()) return std::string("empty file name");
        std::error_code ec;
        if (!std::filesystem::is_regular_file(text, ec)) return fmt::format("{}: no such file", text);
        return std::string();
      },
      "FILE");
}

/// One line for a command-line error: "<program>: error: <option>: <what> (--help lists the options)".
inline void one_line_usage_errors(CLI::App& app, std::string program) {
  app.failure_message([program = std::move(program)](const CLI::App*, const CLI::Error& e) {
    return fmt::format("{}: error: {} (--help lists the options)\n", program, e.what());
  });
}

/// Parses argv; returns the code to exit with now (0 after --help/--version, 2 with one
/// line on stderr for any command-line error) or nullopt to go on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, the version or the one error line
    return code == 0 ? kExitDone : kExitUsage;
  }
  return std::nullopt;
}

}  // namespace dofbox

#include "dofbox/lab/register_values.hpp"

#include <cmath>
#include <exception>
#include <numbers>

#include <fmt/format.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/base/strict_number.hpp"

namespace dofbox {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
}  // namespace

double parse_si_value(const RegisterInfo& r, const std::string& text) {
  // The number before the unit; a text that is no number at all (hex among them) is
  // refused with the whole text's reason.
  const StrictNumber whole = parse_strict_number(text);
  const std::size_t used = whole.ok() ? text.size() : decimal_number_length(text);
  const bool hex = text.find_first_of("xX") != std::string::npos && text.find_first_of("xX") <= 2;
  const StrictNumber parsed = whole.ok() || used == 0 || hex ? whole : parse_strict_number(text.substr(0, used));
  if (!parsed.ok()) throw RangeError(fmt::format("{}: '{}' is {}", r.name, text, parsed.problem));
  const double number = parsed.value;
  std::string unit = text.substr(used);
  while (!unit.empty() && unit.front() == ' ') unit.erase(0, 1);
  if (unit.empty() || unit == r.unit) return number;
  if (r.unit == "rad" && (unit == "deg" || unit == "°")) return number / kDegPerRad;
  if (r.unit == "rad/s" && unit == "deg/s") return number / kDegPerRad;
  if (r.unit == "s" && unit == "ms") return number / 1000.0;
  if (r.unit == "A" && unit == "mA") return number / 1000.0;
  throw RangeError(fmt::format("{}: unknown unit '{}' (the register is in {}{})", r.name, unit,
                               r.unit.empty() ? "plain numbers" : r.unit,
                               r.unit == "rad" ? "; deg is accepted" : ""));
}

std::string si_text(const RegisterInfo& r, double si) {
  if (r.unit.empty()) return fmt::format("{:.6g}", si);
  std::string s = fmt::format("{:.6g} {}", si, r.unit);
  if (r.unit == "rad") s += fmt::format(" = {:.4g} deg", si * kDegPerRad);
  if (r.unit == "rad/s") s += fmt::format(" = {:.4g} deg/s", si * kDegPerRad);
  return s;
}

std::string value_text(const RegisterInfo& r, std::int64_t raw) {
  if (r.unit.empty() && r.scale == 1.0) {
    return fmt::format("raw {} (0x{:X})", raw, static_cast<std::uint64_t>(raw) & 0xFFFF);
  }
  return fmt::format("raw {} = {}", raw, si_text(r, r.to_si(raw)));
}

std::string limits_text(const RegisterInfo& r) {
  if (r.unit == "rad") {
    return fmt::format("[{:.4g}, {:.4g}] deg (raw {}..{})", r.to_si(r.min) * kDegPerRad, r.to_si(r.max) * kDegPerRad,
                       r.min, r.max);
  }
  if (r.unit.empty() && r.scale == 1.0) return fmt::format("[{}, {}]", r.min, r.max);
  return fmt::format("[{:.6g}, {:.6g}] {} (raw {}..{})", r.to_si(r.min), r.to_si(r.max), r.unit, r.min, r.max);
}

std::int64_t checked_raw(const RegisterInfo& r, const std::string& text, bool raw_input) {
  if (!r.writable()) throw RangeError(fmt::format("register {} is read-only", r.name));
  double raw = 0.0;
  std::string shown = text;
  if (raw_input) {
    std::size_t used = 0;
    try {
      raw = static_cast<double>(std::stoll(text, &used, 0));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size()) throw RangeError(fmt::format("{}: --raw '{}' is not an integer", r.name, text));
  } else {
    const double si = parse_si_value(r, text);
    raw = std::round(si / r.scale);
    shown = fmt::format("{} ({})", text, si_text(r, si));
  }
  if (!(raw >= static_cast<double>(r.min) && raw <= static_cast<double>(r.max))) {
    throw RangeError(fmt::format("{}: {} is outside the register's limits {}; nothing sent", r.name, shown,
                                 limits_text(r)));
  }
  return static_cast<std::int64_t>(raw);
}

}  // namespace dofbox

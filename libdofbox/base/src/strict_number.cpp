#include "dofbox/base/strict_number.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdlib>

namespace dofbox {
namespace {

bool digit(char c) { return c >= '0' && c <= '9'; }

// Length of the longest prefix of `s` that is a plain decimal number, 0 if none.
std::size_t decimal_prefix(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && digit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    const std::size_t exponent_start = j;
    while (j < s.size() && digit(s[j])) ++j;
    if (j > exponent_start) i = j;
  }
  return i;
}

bool all_zero_mantissa(std::string_view s) {
  for (char c : s) {
    if (c == 'e' || c == 'E') break;
    if (c >= '1' && c <= '9') return false;
  }
  return true;
}

}  // namespace

std::size_t decimal_number_length(std::string_view text) { return decimal_prefix(text); }

std::string_view trim_blanks(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

StrictNumber parse_strict_number(std::string_view text) {
  StrictNumber r;
  if (text.empty()) {
    r.problem = "empty (not a number)";
    return r;
  }
  std::string_view body = text;
  if (body.front() == '+' || body.front() == '-') body.remove_prefix(1);
  if (body.size() >= 2 && body[0] == '0' && (body[1] == 'x' || body[1] == 'X')) {
    r.problem = "hexadecimal (not accepted: type a decimal number)";
    return r;
  }
  std::string lower;
  for (char c : body) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "inf" || lower == "infinity" || lower == "nan") {
    r.problem = "not finite (a finite decimal number is needed)";
    return r;
  }
  const std::size_t used = decimal_prefix(text);
  if (used == 0) {
    r.problem = "not a number";
    return r;
  }
  if (used != text.size()) {
    r.problem = "not a number";
    return r;
  }
  // from_chars does not accept a leading '+'.
  std::string_view digits = text.front() == '+' ? text.substr(1) : text;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && value == 0.0 && !all_zero_mantissa(digits))) {
    // Which way it left the doubles: strtod says (HUGE_VAL above, ~0 below).
    const std::string copy(digits);
    errno = 0;
    const double rough = std::strtod(copy.c_str(), nullptr);
    r.problem = std::abs(rough) > 1.0 ? "too large for a double (overflow)"
                                      : "too small to be told from 0 (underflow)";
    return r;
  }
  if (ec != std::errc() || end != digits.data() + digits.size() || !std::isfinite(value)) {
    r.problem = "not a number";
    return r;
  }
  r.value = value;
  return r;
}

}  // namespace dofbox

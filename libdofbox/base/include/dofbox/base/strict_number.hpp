#pragma once
// The one parser of a number a person typed (a command-line value, an answer at a
// prompt, a fixture command of dofbox-sim, a gait segment): all of the text, plain
// decimal only. Refused, each with its own reason: an empty text, anything after the
// number, hexadecimal and hex floats ("0x1p3" is not 8), inf and nan, a value beyond a
// double (overflow) and one too small to be told from 0 (underflow: "1e-400").
#include <cmath>
#include <string>
#include <string_view>

namespace dofbox {

struct StrictNumber {
  double value{NAN};
  std::string problem;  ///< "" when `value` is good; else a phrase: "'<text>' is <problem>"
  bool ok() const { return problem.empty(); }
};

/// Parses all of `text`: [+-] digits [. digits] [e|E [+-] digits] (or [+-] . digits ...).
StrictNumber parse_strict_number(std::string_view text);

/// Length of the plain decimal number `text` starts with (0 if none): for a number
/// followed by a unit ("250ms"); the number itself then goes to parse_strict_number.
std::size_t decimal_number_length(std::string_view text);

/// `text` without leading and trailing blanks (spaces, tabs, CR, LF).
std::string_view trim_blanks(std::string_view text);

}  // namespace dofbox

#pragma once
// A register value as a person types it ("30deg", "0.5 rad", "-20", "250ms", "100mA",
// or a raw integer) and as a person reads it ("raw 256 = 0.523599 rad = 30 deg"): the
// parsing and range checks of the bench tool's `set`, written once so that every front
// end (the command line, the dashboard's page) refuses the same values with the same
// words. Nothing here touches the bus: a refused value is refused before anything is sent.
#include <cstdint>
#include <string>

#include "dofbox/module/register_map.hpp"

namespace dofbox {

/// The SI value of `text` for register `r`: a number, optionally followed by the
/// register's unit or an accepted alternative (deg for rad, deg/s for rad/s, ms for s,
/// mA for A). The number is plain decimal (parse_strict_number: no hex, inf or nan).
/// Throws RangeError naming the register and the reason for a non-number or an unknown
/// unit.
double parse_si_value(const RegisterInfo& r, const std::string& text);

/// "0.523599 rad = 30 deg", "0.25 s", "120".
std::string si_text(const RegisterInfo& r, double si);

/// "raw 256 = 0.523599 rad = 30 deg" / "raw 219 (0xDB)".
std::string value_text(const RegisterInfo& r, std::int64_t raw);

/// The register's limits in the user's units: "[-90, 90] deg (raw -768..768)".
std::string limits_text(const RegisterInfo& r);

/// The raw value of a user value (SI text, or an integer when `raw_input`), checked
/// against the register map. Throws RangeError (nothing is sent) for a read-only
/// register, a value that does not parse, or one outside the register's limits (the
/// limits in the message).
std::int64_t checked_raw(const RegisterInfo& r, const std::string& text, bool raw_input);

}  // namespace dofbox

#pragma once
// The module's own limits on a setpoint, tighter than the register map's: the
// position_min/max a student set for the joint, and the pwm_limit. Read from the module
// before a write, so that every front end (the command line's `set`, the dashboard)
// refuses the same values with the same words, before anything is sent.
#include <cstdint>
#include <optional>
#include <string>

#include "dofbox/bus/module_bus.hpp"
#include "dofbox/module/register_map.hpp"

namespace dofbox {

/// Why writing `raw` to register `r` of module `address` must be refused ("" is never
/// returned: no value means the write may go ahead). `module_words` names the module in
/// the message: "the module" gives "outside the module's position_min/max ...",
/// "module m1" gives "outside module m1's position_min/max ...". Registers other than
/// position_setpoint and pwm_setpoint have no module limit.
std::optional<std::string> module_limit_refusal(ModuleBus& bus, std::uint8_t address, const RegisterInfo& r,
                                                std::int64_t raw, const std::string& module_words);

}  // namespace dofbox

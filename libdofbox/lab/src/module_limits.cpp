#include "dofbox/lab/module_limits.hpp"

#include <cstdlib>
#include <numbers>

#include <fmt/format.h>

namespace dofbox {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
}  // namespace

std::optional<std::string> module_limit_refusal(ModuleBus& bus, std::uint8_t address, const RegisterInfo& r,
                                                std::int64_t raw, const std::string& module_words) {
  if (r.name == "position_setpoint") {
    const auto lo = bus.get_raw(address, "position_min");
    const auto hi = bus.get_raw(address, "position_max");
    if (raw < lo || raw > hi) {
      return fmt::format("position_setpoint: {:.4g} deg is outside {}'s position_min/max [{:.4g}, {:.4g}] deg; "
                         "nothing sent", r.to_si(raw) * kDegPerRad, module_words, r.to_si(lo) * kDegPerRad,
                         r.to_si(hi) * kDegPerRad);
    }
  }
  if (r.name == "pwm_setpoint") {
    const auto limit = bus.get_raw(address, "pwm_limit");
    if (std::abs(raw) > limit) {
      return fmt::format("pwm_setpoint: {} is beyond {}'s pwm_limit of {}; nothing sent", raw, module_words, limit);
    }
  }
  return std::nullopt;
}

}  // namespace dofbox

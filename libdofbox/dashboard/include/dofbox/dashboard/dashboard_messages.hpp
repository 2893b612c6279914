#pragma once
// The messages between the dashboard's page and its server (docs/dashboard.md), JSON
// text over one WebSocket. The page asks; the server refuses what the command line
// would refuse (an unknown register, a value outside the register map's limits, a unit
// the register does not take) with the same words, before anything reaches the bus:
//
//   page -> server  {"type": "set",  "id": 7, "module": "0x10", "register": "KP", "value": "120"}
//                   {"type": "step", "id": 8, "module": "0x10", "size": "10deg", "duration": "0.4s"}
//                   {"type": "stop_all", "id": 9}     {"type": "refresh", "id": 10}
//   server -> page  {"type": "reply", "id": 7, "text": "..."}   {"type": "refused", "id": 7, "error": "..."}
//                   hello, samples, registers, step_result, port (below)
//
// Only registers a person tunes at the bench are written from the page (kPageWritable):
// the watchdog, the encoder zero and the position limits stay the program's.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dofbox/base/errors.hpp"
#include "dofbox/module/register_map.hpp"

namespace dofbox {

/// Registers the page may write.
inline constexpr std::array<std::string_view, 11> kPageWritable{
    "mode", "position_setpoint", "speed_setpoint", "pwm_setpoint", "KP", "KpDivPos",
    "KD",   "KdDivPos",          "KI",             "KiDivPos",     "pwm_limit"};

/// A message longer than this is refused unread.
inline constexpr std::size_t kMaxMessageBytes = 4096;

/// Step experiment limits: duration [s] and size [rad] (half the output's travel).
inline constexpr double kStepMinDuration_s = 0.05;
inline constexpr double kStepMaxDuration_s = 5.0;

/// Write one register of one module: raw value already checked against the register map.
struct SetRegisterRequest {
  std::uint8_t address{};
  const RegisterInfo* reg{};
  std::int64_t raw{};
  std::string shown;  ///< what the page typed, for the reply
};
/// A position step of `size_counts` from where the module is held, recorded for `duration_s`.
struct StepRequest {
  std::uint8_t address{};
  std::int64_t size_counts{};
  double duration_s{};
};
struct StopAllRequest {};
struct RefreshRequest {};

struct DashboardRequest {
  std::optional<std::int64_t> id;  ///< echoed in the reply; absent when the page sent none
  std::variant<SetRegisterRequest, StepRequest, StopAllRequest, RefreshRequest> what;
};

/// A message refused before anything was sent: what was wrong, and the request id
/// when the message carried a readable one.
class RefusedRequest : public Error {
 public:
  RefusedRequest(std::optional<std::int64_t> id, const std::string& message) : Error(message), id_(id) {}
  std::optional<std::int64_t> id() const { return id_; }

 private:
  std::optional<std::int64_t> id_;
};

/// Parses and checks one message from the page against the register map and the
/// modules found by the scan. Throws RefusedRequest naming the field and the value:
/// not JSON, not an object, too long, an unknown "type", a missing or mistyped field, a
/// module not on the bus, an unknown register (the known ones listed), a register the
/// page may not write, a value outside its limits or in a unit it does not take, a mode
/// that is not off/pwm/speed/position (or 0..3), a step of zero or beyond the register's
/// range, a duration outside [kStepMinDuration_s, kStepMaxDuration_s].
DashboardRequest parse_dashboard_request(std::string_view text, std::span<const std::uint8_t> modules,
                                         const RegisterMap& map = RegisterMap::shipped());

/// {"type":"reply","id":..,"text":..} ("id": null without an id).
std::string reply_message(std::optional<std::int64_t> id, std::string_view text);
/// {"type":"refused","id":..,"error":..}.
std::string refusal_message(std::optional<std::int64_t> id, std::string_view error);

/// The four live quantities of one module at one sample.
struct ModuleSample {
  double position_deg{};   ///< encoder_position
  double setpoint_deg{};   ///< position_setpoint
  double current_A{};      ///< motor_current
  double pwm{};            ///< applied_pwm
};
/// Samples of every module at the same bench times.
struct SampleBatch {
  std::vector<std::uint8_t> modules;
  std::vector<double> time_s;                    ///< bench clock
  std::vector<std::vector<ModuleSample>> values; ///< [sample][module]
};
/// {"type":"samples","t":[..],"modules":{"0x10":{"position_deg":[..],"setpoint_deg":[..],
/// "current_A":[..],"pwm":[..]},..}}.
std::string samples_message(const SampleBatch& batch);

/// "0x10".
std::string module_key(std::uint8_t address);

}  // namespace dofbox

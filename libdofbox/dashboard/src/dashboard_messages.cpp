#include "dofbox/dashboard/dashboard_messages.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dofbox/lab/register_values.hpp"

namespace dofbox {

namespace {

using nlohmann::json;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

std::string modules_text(std::span<const std::uint8_t> modules) {
  std::string s;
  for (auto a : modules) s += (s.empty() ? "" : " ") + module_key(a);
  return s.empty() ? "none" : s;
}

/// The request's fields, each refused with the id and the field's name.
class Fields {
 public:
  Fields(const json& j, std::optional<std::int64_t> id) : j_(j), id_(id) {}

  [[noreturn]] void refuse(const std::string& message) const { throw RefusedRequest(id_, message); }

  const json& required(const char* name) const {
    if (!j_.contains(name)) refuse(fmt::format("{} message: field '{}' missing", type(), name));
    return j_.at(name);
  }
  std::string text(const char* name) const {
    const json& v = required(name);
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number()) return v.dump();
    refuse(fmt::format("{} message: field '{}' must be a string or a number, got {}", type(), name, v.dump()));
  }
  std::string type() const { return j_.at("type").get<std::string>(); }

  std::uint8_t module(std::span<const std::uint8_t> modules) const {
    const std::string text = this->text("module");
    std::size_t used = 0;
    long value = -1;
    try {
      value = std::stol(text, &used, 0);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() || value < 0 || value > 0x7F) {
      refuse(fmt::format("module '{}' is not an I2C address (0x08..0x77)", text));
    }
    const auto a = static_cast<std::uint8_t>(value);
    if (std::find(modules.begin(), modules.end(), a) == modules.end()) {
      refuse(fmt::format("module {} is not on this bus (the scan found: {})", module_key(a), modules_text(modules)));
    }
    return a;
  }

 private:
  const json& j_;
  std::optional<std::int64_t> id_;
};

std::optional<std::int64_t> read_id(const json& j) {
  if (!j.contains("id")) return std::nullopt;
  const json& v = j.at("id");
  if (v.is_number_integer()) return v.get<std::int64_t>();
  if (v.is_number_unsigned() && v.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT64_MAX)) {
    return static_cast<std::int64_t>(v.get<std::uint64_t>());
  }
  throw RefusedRequest(std::nullopt, fmt::format("field 'id' must be an integer, got {}", v.dump()));
}

std::int64_t mode_raw(const Fields& f, const std::string& text) {
  static constexpr std::array<std::string_view, 4> names{"off", "pwm", "speed", "position"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (text == names[i] || text == std::to_string(i)) return static_cast<std::int64_t>(i);
  }
  f.refuse(fmt::format("mode: '{}' is not a mode (off, pwm, speed, position, or 0..3)", text));
}

SetRegisterRequest parse_set(const Fields& f, std::span<const std::uint8_t> modules, const RegisterMap& map) {
  SetRegisterRequest r;
  const std::string name = f.text("register");
  const RegisterInfo* reg = map.find(name);
  if (reg == nullptr) {
    try {
      (void)map.at(name);  // its message lists the known registers
    } catch (const Error& e) {
      f.refuse(e.what());
    }
  }
  if (std::find(kPageWritable.begin(), kPageWritable.end(), reg->name) == kPageWritable.end()) {
    std::string allowed;
    for (auto n : kPageWritable) allowed += (allowed.empty() ? "" : ", ") + std::string(n);
    f.refuse(fmt::format("register {} is not written from the dashboard (it writes {})", reg->name, allowed));
  }
  r.address = f.module(modules);
  r.reg = reg;
  r.shown = f.text("value");
  if (reg->name == "mode") {
    r.raw = mode_raw(f, r.shown);
    return r;
  }
  try {
    r.raw = checked_raw(*reg, r.shown, false);
  } catch (const Error& e) {
    f.refuse(e.what());
  }
  return r;
}

double parse_duration_s(const Fields& f, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = text.substr(used);
  while (!unit.empty() && unit.front() == ' ') unit.erase(0, 1);
  if (used == 0 || !std::isfinite(value) || !(unit.empty() || unit == "s" || unit == "ms")) {
    f.refuse(fmt::format("step duration: '{}' is not a time (seconds, or with the unit s or ms)", text));
  }
  if (unit == "ms") value /= 1000.0;
  if (!(value >= kStepMinDuration_s && value <= kStepMaxDuration_s)) {
    f.refuse(fmt::format("step duration: {} is outside {:g} .. {:g} s", text, kStepMinDuration_s, kStepMaxDuration_s));
  }
  return value;
}

StepRequest parse_step(const Fields& f, std::span<const std::uint8_t> modules, const RegisterMap& map) {
  StepRequest s;
  s.address = f.module(modules);
  const RegisterInfo& setpoint = map.at("position_setpoint");
  const std::string size_text = f.text("size");
  double size_rad = 0.0;
  try {
    size_rad = parse_si_value(setpoint, size_text);
  } catch (const Error& e) {
    f.refuse(fmt::format("step size: {}", e.what()));
  }
  const double counts = std::round(size_rad / setpoint.scale);
  const double widest = static_cast<double>(setpoint.max - setpoint.min);
  if (counts == 0.0 || std::abs(counts) > widest) {
    f.refuse(fmt::format("step size: {} is {} counts; a step is 1 .. {} counts ({:.4g} deg) either way", size_text,
                         counts, widest, widest * setpoint.scale * kDegPerRad));
  }
  s.size_counts = static_cast<std::int64_t>(counts);
  s.duration_s = parse_duration_s(f, f.text("duration"));
  return s;
}

}  // namespace

std::string module_key(std::uint8_t address) { return fmt::format("0x{:02X}", address); }

DashboardRequest parse_dashboard_request(std::string_view text, std::span<const std::uint8_t> modules,
                                         const RegisterMap& map) {
  if (text.size() > kMaxMessageBytes) {
    throw RefusedRequest(std::nullopt, fmt::format("message of {} bytes refused unread (at most {})", text.size(),
                                                   kMaxMessageBytes));
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw RefusedRequest(std::nullopt, fmt::format("message is not JSON (byte {}): {}", e.byte,
                                                   std::string(text.substr(0, 80))));
  }
  if (!j.is_object()) throw RefusedRequest(std::nullopt, fmt::format("message is not a JSON object: {}", j.dump().substr(0, 80)));
  DashboardRequest request;
  request.id = read_id(j);
  if (!j.contains("type") || !j.at("type").is_string()) {
    throw RefusedRequest(request.id, "message has no \"type\" (set, step, stop_all, refresh)");
  }
  const Fields f(j, request.id);
  const std::string type = f.type();
  if (type == "set") {
    request.what = parse_set(f, modules, map);
  } else if (type == "step") {
    request.what = parse_step(f, modules, map);
  } else if (type == "stop_all") {
    request.what = StopAllRequest{};
  } else if (type == "refresh") {
    request.what = RefreshRequest{};
  } else {
    f.refuse(fmt::format("unknown message type '{}' (set, step, stop_all, refresh)", type.substr(0, 40)));
  }
  return request;
}

std::string reply_message(std::optional<std::int64_t> id, std::string_view text) {
  json j{{"type", "reply"}, {"text", text}};
  j["id"] = id ? json(*id) : json(nullptr);
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string refusal_message(std::optional<std::int64_t> id, std::string_view error) {
  json j{{"type", "refused"}, {"error", error}};
  j["id"] = id ? json(*id) : json(nullptr);
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string samples_message(const SampleBatch& batch) {
  json modules = json::object();
  for (std::size_t m = 0; m < batch.modules.size(); ++m) {
    json pos = json::array(), sp = json::array(), cur = json::array(), pwm = json::array();
    for (const auto& row : batch.values) {
      const ModuleSample& s = row.at(m);
      pos.push_back(std::round(s.position_deg * 1e3) / 1e3);
      sp.push_back(std::round(s.setpoint_deg * 1e3) / 1e3);
      cur.push_back(std::round(s.current_A * 1e4) / 1e4);
      pwm.push_back(s.pwm);
    }
    modules[module_key(batch.modules[m])] = {{"position_deg", pos}, {"setpoint_deg", sp}, {"current_A", cur}, {"pwm", pwm}};
  }
  json t = json::array();
  for (double v : batch.time_s) t.push_back(std::round(v * 1e5) / 1e5);
  return json{{"type", "samples"}, {"t", t}, {"modules", modules}}.dump();
}

}  // namespace dofbox

#include "dofbox/module/firmware.hpp"

#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "dofbox/base/errors.hpp"

namespace dofbox {
namespace {

// Order must match Firmware::Reg.
constexpr std::array<std::string_view, 25> register_names = {
    "device_id", "firmware_version", "status", "mode", "position_setpoint", "speed_setpoint",
    "pwm_setpoint", "encoder_position", "potentiometer", "speed", "motor_current", "applied_pwm",
    "KP", "KpDivPos", "KdDivPos", "KD", "KI", "KiDivPos", "pwm_limit", "position_min",
    "position_max", "integral_limit", "watchdog_timeout", "encoder_zero", "tick_counter"};

constexpr std::int32_t pwm_min = -128;  // handout 5.4.1.1
constexpr std::int32_t pwm_max = 127;

}  // namespace

Firmware::Firmware(const RegisterMap& map, int tick_rate_Hz)
    : map_(&map), tick_rate_Hz_(tick_rate_Hz) {
  static_assert(register_names.size() == register_count);
  register_at_address_.fill(-1);
  for (std::size_t i = 0; i < register_count; ++i) {
    const RegisterInfo* r = map.find(register_names[i]);
    if (r == nullptr) {
      throw Error(fmt::format("register map lacks '{}', which the firmware implements",
                              register_names[i]));
    }
    infos_[i] = r;
    register_at_address_[r->address] = static_cast<std::int8_t>(i);
  }
  reset();
}

void Firmware::reset() {
  for (std::size_t i = 0; i < register_count; ++i) {
    values_[i] = static_cast<std::int32_t>(infos_[i]->reset);
  }
  pid_ = {};
  speed_setpoint_accumulator_ = 0;
  encoder_zero_offset_ = encoder_counter_;
  position_history_.fill(0);
  history_index_ = 0;
  ticks_since_bus_ = 0;
  applied_pwm_ = 0;
}

int Firmware::index_at(std::uint8_t address) const { return register_at_address_[address]; }

std::int16_t Firmware::position_counts() const {
  // 16-bit wrap-around difference, as the MCU's counter arithmetic does.
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(encoder_counter_ - encoder_zero_offset_));
}

PidGains Firmware::gains() const {
  PidGains g;
  g.KP = static_cast<std::uint16_t>(value(Reg::KP));
  g.KpDivPos = static_cast<std::uint8_t>(value(Reg::KpDivPos));
  g.KD = static_cast<std::uint16_t>(value(Reg::KD));
  g.KdDivPos = static_cast<std::uint8_t>(value(Reg::KdDivPos));
  g.KI = static_cast<std::uint16_t>(value(Reg::KI));
  g.KiDivPos = static_cast<std::uint8_t>(value(Reg::KiDivPos));
  g.integral_limit = static_cast<std::int16_t>(value(Reg::integral_limit));
  return g;
}

bool Firmware::i2c_write(std::uint8_t address, std::span<const std::uint8_t> bytes) {
  ticks_since_bus_ = 0;
  std::vector<std::pair<Reg, std::int32_t>> pending;
  std::size_t offset = 0;
  bool valid = !bytes.empty();
  while (valid && offset < bytes.size()) {
    const std::size_t cursor = address + offset;
    const int index = cursor < 256 ? index_at(static_cast<std::uint8_t>(cursor)) : -1;
    if (index < 0) { valid = false; break; }
    const RegisterInfo& r = *infos_[static_cast<std::size_t>(index)];
    const auto size = static_cast<std::size_t>(r.size_bytes());
    if (!r.writable() || offset + size > bytes.size()) { valid = false; break; }
    const std::int64_t raw = r.decode(bytes.subspan(offset, size));
    if (raw < r.min || raw > r.max) { valid = false; break; }
    pending.emplace_back(static_cast<Reg>(index), static_cast<std::int32_t>(raw));
    offset += size;
  }
  if (!valid) {
    set(Reg::status, value(Reg::status) | status_flag::rejected_write);
    return false;
  }
  for (const auto& [reg, raw] : pending) apply_write(reg, raw);
  return true;
}

void Firmware::apply_write(Reg r, std::int32_t raw) {
  switch (r) {
    case Reg::status:  // write 1 to clear
      set(Reg::status, value(Reg::status) & ~raw);
      return;
    case Reg::encoder_zero:
      if (raw == 1) {
        // The present position becomes 0 and the setpoint follows, so that zeroing
        // in position mode does not make the module jump.
        encoder_zero_offset_ = encoder_counter_;
        set(Reg::position_setpoint, 0);
        speed_setpoint_accumulator_ = 0;
        pid_.previous_error = 0;
        position_history_.fill(0);
      }
      return;
    case Reg::mode: {
      const auto previous = value(Reg::mode);
      set(Reg::mode, raw);
      if (raw != previous) {
        // Bumpless entry: no derivative kick from a stale e(k-1), no old integral.
        pid_.integral_accumulator = 0;
        pid_.previous_error = saturate_int16(value(Reg::position_setpoint) - position_counts());
        if (raw == static_cast<std::int32_t>(ControlMode::speed)) {
          speed_setpoint_accumulator_ = std::int32_t{position_counts()} * 256;
          pid_.previous_error = 0;
        }
        if (raw != static_cast<std::int32_t>(ControlMode::off)) {
          set(Reg::status, value(Reg::status) & ~status_flag::watchdog_tripped);
        }
      }
      return;
    }
    default:
      set(r, raw);
  }
}

bool Firmware::i2c_read(std::uint8_t address, std::span<std::uint8_t> out) {
  ticks_since_bus_ = 0;
  if (address + out.size() > 256) return false;
  std::fill(out.begin(), out.end(), std::uint8_t{0});
  // A read may begin in the low byte of a 16-bit register: start one address early.
  const std::size_t end = address + out.size();
  for (std::size_t a = (address > 0 ? address - 1 : 0); a < end; ++a) {
    const int index = index_at(static_cast<std::uint8_t>(a));
    if (index < 0) continue;
    const RegisterInfo& r = *infos_[static_cast<std::size_t>(index)];
    if (!r.readable()) continue;
    const std::vector<std::uint8_t> bytes = r.encode(value(static_cast<Reg>(index)));
    for (std::size_t k = 0; k < bytes.size(); ++k) {
      const std::size_t at = a + k;
      if (at >= address && at < end) out[at - address] = bytes[k];
    }
  }
  return true;
}

std::int64_t Firmware::read(std::string_view name) const {
  const RegisterInfo& r = map_->at(name);
  const int index = index_at(r.address);
  if (!r.readable()) throw Error(fmt::format("register {} is write-only", name));
  return value(static_cast<Reg>(index));
}

void Firmware::write(std::string_view name, std::int64_t raw) {
  const RegisterInfo& r = map_->at(name);
  if (!r.writable()) throw Error(fmt::format("register {} is read-only", name));
  r.check_raw(raw);
  const std::vector<std::uint8_t> bytes = r.encode(raw);
  if (!i2c_write(r.address, bytes)) {
    throw Error(fmt::format("firmware rejected write of {} to {}", raw, name));
  }
}

std::int16_t Firmware::run_position_law(std::int32_t setpoint) {
  const std::int32_t low = value(Reg::position_min);
  const std::int32_t high = std::max(low, value(Reg::position_max));
  const std::int32_t limited = std::clamp(setpoint, low, high);
  if (limited != setpoint) set(Reg::status, value(Reg::status) | status_flag::setpoint_clamped);
  const PidTerms terms =
      pid_tick(gains(), pid_, static_cast<std::int16_t>(limited), position_counts());
  return terms.output;
}

std::int16_t Firmware::tick(const SensorSample& sample) {
  encoder_counter_ = static_cast<std::uint16_t>(sample.encoder_counter);
  const std::int16_t position = position_counts();

  // Sensor registers first, so a read during the next period sees this sample.
  const std::int16_t oldest = position_history_[history_index_];
  position_history_[history_index_] = position;
  history_index_ = (history_index_ + 1) % position_history_.size();
  set(Reg::encoder_position, position);
  set(Reg::speed, saturate_int16(std::int32_t{position} - oldest));
  set(Reg::potentiometer, sample.potentiometer_counts);
  set(Reg::motor_current, sample.current_counts);
  set(Reg::tick_counter, (value(Reg::tick_counter) + 1) & 0xFFFF);

  // Watchdog: ticks since the last bus transaction, compared in integer milliseconds.
  ++ticks_since_bus_;
  const std::int32_t watchdog_ms = value(Reg::watchdog_ms);
  if (watchdog_ms > 0 && mode() != ControlMode::off &&
      std::uint64_t{ticks_since_bus_} * 1000u >= std::uint64_t(watchdog_ms) * std::uint64_t(tick_rate_Hz_)) {
    set(Reg::mode, static_cast<std::int32_t>(ControlMode::off));
    set(Reg::status, value(Reg::status) | status_flag::watchdog_tripped);
  }

  std::int32_t u = 0;
  switch (mode()) {
    case ControlMode::off:
      u = 0;
      break;
    case ControlMode::pwm:
      u = value(Reg::pwm_setpoint);
      break;
    case ControlMode::speed: {
      // Speed mode moves the position setpoint by speed_setpoint/256 counts per tick and
      // lets the position law follow it; the accumulator stops at the position limits.
      const std::int32_t low = value(Reg::position_min) * 256;
      const std::int32_t high = value(Reg::position_max) * 256;
      speed_setpoint_accumulator_ =
          std::clamp(speed_setpoint_accumulator_ + value(Reg::speed_setpoint), low, high);
      u = run_position_law(shift_right(speed_setpoint_accumulator_, 8));
      break;
    }
    case ControlMode::position:
      u = run_position_law(value(Reg::position_setpoint));
      break;
  }
  applied_pwm_ = clamp_pwm(u, value(Reg::pwm_limit), pwm_min, pwm_max);
  std::int32_t status = value(Reg::status);
  if (applied_pwm_ != u) status |= status_flag::pwm_saturated;
  else status &= ~status_flag::pwm_saturated;
  set(Reg::status, status);
  set(Reg::applied_pwm, applied_pwm_);
  return applied_pwm_;
}

}  // namespace dofbox

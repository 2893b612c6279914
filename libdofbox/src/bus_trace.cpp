#include "dofbox/bus_trace.hpp"

#include "dofbox/interrupt.hpp"

namespace dofbox {

BusTrace record_after_write(Exercise& ex, std::span<const CycleWrite> writes, double duration_s) {
  ModuleBus& bus = ex.bus();
  const RegisterMap& map = bus.map();
  const std::uint8_t a = ex.module();
  const std::vector<CycleRead> reads{{a, &map.at("encoder_position")}, {a, &map.at("tick_counter")},
                                     {a, &map.at("applied_pwm")}};
  BusTrace trace;
  trace.write_time_s = ex.clock().now_s();
  std::int64_t last_raw = -1, unwrapped = 0;
  bool first = true;
  while (first || ex.clock().now_s() - trace.write_time_s < duration_s) {
    check_interrupt();
    const auto values = bus.cycle(first ? writes : std::span<const CycleWrite>{}, reads);
    first = false;
    const std::int64_t raw = values[1];
    if (last_raw < 0) {
      unwrapped = raw;
    } else {
      unwrapped += (raw - last_raw + 65536) % 65536;
    }
    last_raw = raw;
    trace.samples.push_back({ex.clock().now_s(), unwrapped, static_cast<double>(values[0]), static_cast<double>(values[2])});
  }
  return trace;
}

std::vector<BusSample> per_tick(const BusTrace& trace) {
  std::vector<BusSample> out;
  for (const auto& s : trace.samples) {
    if (out.empty() || s.tick > out.back().tick) out.push_back(s);
  }
  return out;
}

std::int64_t first_reacting_tick(const std::vector<BusSample>& ticks, std::int64_t write_tick, double pwm_before,
                                 int direction, double threshold_pwm) {
  for (const auto& s : ticks) {
    if (s.tick < write_tick) continue;
    if (direction * (s.pwm - pwm_before) >= threshold_pwm) return s.tick;
  }
  return write_tick + 1;
}

void program_pd_gains(ModuleBus& bus, std::uint8_t address, const PidGains& gains) {
  bus.set_raw(address, "KI", 0);
  bus.set_raw(address, "KP", gains.KP);
  bus.set_raw(address, "KpDivPos", gains.KpDivPos);
  bus.set_raw(address, "KD", gains.KD);
  bus.set_raw(address, "KdDivPos", gains.KdDivPos);
}

}  // namespace dofbox

#include "dofbox/base/real_time_pacer.hpp"

#include <cmath>
#include <thread>

#include <fmt/format.h>

#include "dofbox/base/errors.hpp"

namespace dofbox {

RealTimePacer::RealTimePacer(double speed, double max_lag_s) : speed_(speed) {
  if (!std::isfinite(speed) || !(speed > 0.0)) {
    throw RangeError(fmt::format("RealTimePacer: speed {} must be finite and > 0 (x real time)", speed));
  }
  if (!std::isfinite(max_lag_s) || max_lag_s < 0.0) {
    throw RangeError(fmt::format("RealTimePacer: max_lag_s {} must be finite and >= 0", max_lag_s));
  }
  max_lag_ = std::chrono::duration_cast<WallTime::duration>(std::chrono::duration<double>(max_lag_s));
}

void RealTimePacer::hold(double simulated_s) {
  const WallTime::time_point now = WallTime::now();
  if (!anchored_ || simulated_s < anchor_simulated_s_) {
    anchored_ = true;
    anchor_wall_ = now;
    anchor_simulated_s_ = simulated_s;
    ++anchors_;
    return;
  }
  // Computed from the anchor every time, so rounding and late wake-ups do not add up.
  const WallTime::time_point due =
      anchor_wall_ + std::chrono::duration_cast<WallTime::duration>(
                         std::chrono::duration<double>((simulated_s - anchor_simulated_s_) / speed_));
  if (due > now) {
    std::this_thread::sleep_until(due);
    held_s_ += std::chrono::duration<double>(WallTime::now() - now).count();
  } else if (now - due > max_lag_) {
    anchor_wall_ = now;
    anchor_simulated_s_ = simulated_s;
    ++anchors_;
  }
}

}  // namespace dofbox

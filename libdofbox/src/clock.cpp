#include "dofbox/clock.hpp"

#include <thread>

namespace dofbox {

double WallClock::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void WallClock::sleep_for(double duration_s) {
  if (duration_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(duration_s));
}

void SimulatedClock::advance(double duration_s) {
  if (!(duration_s > 0.0)) return;
  double expected = now_s_.load();
  while (!now_s_.compare_exchange_weak(expected, expected + duration_s)) {
  }
}

}  // namespace dofbox

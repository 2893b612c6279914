#pragma once
// Holds a simulation back to wall time x speed (issue 11: `--view-speed`, so that the
// live view shows a simulated run as it would happen). A simulated run otherwise goes as
// fast as the computer can step it (the simulated clock advances by wire time and waits,
// not by the wall clock), and a window drawing at most 30 frames per wall second would
// show a whole quick run in a frame or two.
//
//   RealTimePacer pacer(1.0);                        // real time
//   world.set_step_observer([&](const RobotWorld& w) { pacer.hold(w.time_s()); });
//
// hold(t) returns once the wall time since the pacer's anchor is at least
// (t - anchor's simulated time) / speed: the simulation never runs ahead. It never makes
// up for lost time: when the simulation falls behind by more than `max_lag_s` (a slow
// machine, or a pause in which nothing was stepped, such as writing results between two
// runs) the anchor moves to the present, so the next steps are shown at the given speed
// instead of being rushed through. Simulated time going backwards (a new world) re-anchors
// too. hold() only sleeps: what is simulated does not depend on it.
//
// Not thread-safe: calls must not overlap (the physics of one world steps on one thread
// at a time).
#include <chrono>
#include <cstdint>

namespace dofbox {

class RealTimePacer {
 public:
  /// `speed`: simulated seconds per wall second (1 = real time), finite, > 0.
  /// `max_lag_s`: how far (wall time) the simulation may fall behind before the pacer
  /// stops trying to catch up, >= 0. Throws RangeError otherwise.
  explicit RealTimePacer(double speed, double max_lag_s = 0.25);

  /// Waits (wall clock) until simulated time `simulated_s` is due.
  void hold(double simulated_s);

  double speed() const { return speed_; }
  /// Wall time spent waiting in hold() so far [s].
  double held_s() const { return held_s_; }
  /// Times the anchor moved (the first hold() included).
  std::int64_t anchors() const { return anchors_; }

 private:
  using WallTime = std::chrono::steady_clock;
  double speed_;
  WallTime::duration max_lag_;
  bool anchored_{false};
  WallTime::time_point anchor_wall_{};
  double anchor_simulated_s_{};
  double held_s_{};
  std::int64_t anchors_{};
};

}  // namespace dofbox

#pragma once
// The exercise's clock on the simulated robot while the live view paces its physics
// (--view-speed; private to lab like exercise_view.hpp).
//
// Why: the simulated robot steps its physics to the clock's present before every bus
// transaction (RobotBench), so the physics of a wait the exercise asks for (a keep-alive
// slice of Exercise::wait, a gait cycle's minimum period) runs inside the next
// transaction, on the simulated bench's thread, while the exercise waits for the reply
// with a wall-clock timeout (>= 5 s on the simulated bench). Unpaced that takes
// milliseconds; held back to wall time x speed it takes the wait's own duration / speed,
// and a long or slowed-down wait would time the transaction out (a retry would then
// change the results).
//
// What: each wait moves the simulated clock on exactly as before, then steps the robot's
// physics to it on the waiting thread (RobotBench::catch_up), where the pacer may hold it
// as long as it likes. A transaction is left with the physics of the wire time since the
// previous one (a few milliseconds). The same steps run at the same simulated times
// with the same registers, so the results are those of an unpaced run.
#include "dofbox/base/clock.hpp"

namespace dofbox {

class RobotBench;

class RobotWaitClock final : public Clock {
 public:
  /// `simulated` is the bench's clock (the one `robot` steps to); both must outlive this.
  RobotWaitClock(Clock& simulated, RobotBench& robot) : simulated_(simulated), robot_(robot) {}
  double now_s() const override { return simulated_.now_s(); }
  void sleep_for(double duration_s) override;

 private:
  Clock& simulated_;
  RobotBench& robot_;
};

}  // namespace dofbox

#include "robot_wait_clock.hpp"

#include "dofbox/sim_robot/robot_bench.hpp"

namespace dofbox {

void RobotWaitClock::sleep_for(double duration_s) {
  simulated_.sleep_for(duration_s);
  robot_.catch_up();
}

}  // namespace dofbox

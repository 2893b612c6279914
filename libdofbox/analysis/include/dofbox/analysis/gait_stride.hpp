#pragma once
// The stride a gait would make per period if nothing slipped (exercise 10, handout
// 5.5.2.1): a prediction from the gait's kinematics and its contact sequence alone, no
// simulation. The gait's commanded angles pose the robot (robot/robot_kinematics.hpp)
// and the no-slip odometry (robot_odometry.hpp) keeps the corner on the floor in place,
// so the stride is what the contact sequence carries forwards. It is the yardstick for a
// measured step: a walk slips a little, a real module lags its command a little.
//
// The odometry works in the robot's walking plane (x forwards, z up): a planar chain
// such as the inchworm. For a robot whose legs swing out of that plane (the dog) the
// prediction is 0 and says nothing.
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/robot/robot_gait.hpp"

namespace dofbox {

/// The no-slip stride of one period [m], signed along x: the second period of a walk
/// that starts from the gait's pose at phase 0 (the first starts from wherever that pose
/// lands). `samples_per_period` poses per period, >= 16; throws RangeError otherwise.
double no_slip_stride_m(const RobotDescription& robot, const Gait& gait, GaitDirection direction,
                        int samples_per_period = 2000);

}  // namespace dofbox

#pragma once
// A robot posed from joint angles alone (a real bench's encoders: the base is not
// measured) may have modules under the floor. rest_on_floor() moves it up or down,
// its base's orientation and horizontal position kept, until its lowest box corner is
// on the floor: what the live view and the bench video draw (issue 11). It is not
// odometry: the robot does not travel, it only stands on the floor.
namespace dofbox {

class RobotWorld;

/// Moves `world`'s free root joint vertically so that the robot's lowest box corner
/// (other colliding geoms: their bounding sphere; visual-only geoms are not counted) touches the floor, then recomputes positions
/// (mj_forward). Returns the height change [m]; 0 when the root is not a free joint.
double rest_on_floor(RobotWorld& world);

}  // namespace dofbox

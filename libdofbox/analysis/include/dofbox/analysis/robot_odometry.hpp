#pragma once
// No-slip odometry of a robot description from its joint angles alone (exercise 10,
// handout 5.5.2.1; issue 11: where a real robot's unmeasured base is drawn): the robot's
// own kinematics (robot/robot_kinematics.hpp) place every module's box at the joint
// angles, the root where the zero pose has it; its 8 corners per module, projected onto
// the walking plane (x towards the robot's front, z up, the world axes of the zero pose),
// and the centre of mass (each module's centre of gravity, 70 mm up its length, handout
// 3.2.1) feed ContactOdometry (contact_odometry.hpp): the shape rests on its support,
// a corner on the floor does not slip.
//
// Besides the distance, it says where the robot stands: world_from_zero_pose() is the
// rigid motion (a turn about y, then x and z) that takes the robot posed with its root at
// the zero pose's placement to its place on the floor.
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "dofbox/robot/robot_description.hpp"

namespace dofbox {

class ContactOdometry;
struct WalkPlanePoint;

class RobotOdometry {
 public:
  /// Keeps a copy of `robot`. Throws RangeError for a robot without modules.
  explicit RobotOdometry(const RobotDescription& robot);
  ~RobotOdometry();
  RobotOdometry(RobotOdometry&&) noexcept;
  RobotOdometry& operator=(RobotOdometry&&) noexcept;

  /// Feeds one pose (joint i is module i; missing angles count as 0); returns the
  /// estimated centre-of-mass x [m], 0 at the first update.
  double update(const std::vector<double>& q_rad);
  /// The estimate of the last update [m] (0 before the first).
  double x_m() const;
  /// Where the last update's pose stands: world = motion * (the pose with its root at
  /// its zero-pose placement). The first update keeps the centre of mass at its x in the
  /// zero pose's frame (a robot that starts flat: identity). Identity before the first.
  Eigen::Isometry3d world_from_zero_pose() const;
  /// Where another pose of the robot (e.g. the commanded one) would stand at this
  /// moment, without updating: on its own support, along x so that the corner the last
  /// update kept in place keeps its x (ContactOdometry::place).
  Eigen::Isometry3d world_from_zero_pose_of(const std::vector<double>& q_rad) const;

 private:
  void shape(const std::vector<double>& q_rad, std::vector<WalkPlanePoint>& points, WalkPlanePoint& com) const;

  RobotDescription robot_;
  double cg_height_m_;
  std::unique_ptr<ContactOdometry> odometry_;
  bool started_{false};
  double x_offset_m_{};
};

}  // namespace dofbox

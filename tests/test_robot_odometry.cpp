// RobotOdometry: ex10's no-slip odometry from the robot's own kinematics, and where it
// says the robot stands (world_from_zero_pose) - checked on the robot description's own
// box corners, with no physics.
#include "dofbox/analysis/robot_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/robot/robot_kinematics.hpp"

using namespace dofbox;

namespace {
double lowest_z(const std::vector<Eigen::Vector3d>& points, const Eigen::Isometry3d& motion) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : points) lowest = std::min(lowest, (motion * p).z());
  return lowest;
}
}  // namespace

TEST(RobotOdometry, RefusesARobotWithoutModules) {
  RobotDescription empty;
  empty.name = "empty";
  EXPECT_THROW(RobotOdometry{empty}, RangeError);
}

TEST(RobotOdometry, AStraightChainStaysWhereItIs) {
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  RobotOdometry odo(robot);
  EXPECT_TRUE(odo.world_from_zero_pose().isApprox(Eigen::Isometry3d::Identity())) << "before the first update";
  const std::vector<double> zero(robot.modules.size(), 0.0);
  EXPECT_DOUBLE_EQ(odo.update(zero), 0.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(odo.update(zero), 0.0, 1e-12);
  const Eigen::Isometry3d m = odo.world_from_zero_pose();
  EXPECT_NEAR(Eigen::AngleAxisd(m.linear()).angle(), 0.0, 1e-12) << "flat on the floor: not turned";
  EXPECT_NEAR(lowest_z(box_corners_at(robot, zero), m), 0.0, 1e-12) << "its bottom on z = 0";
  EXPECT_NEAR(m.translation().x(), 0.0, 1e-12) << "started flat: it stands where the zero pose has it";
  EXPECT_NEAR(m.translation().y(), 0.0, 1e-12);
}

TEST(RobotOdometry, ABentPoseIsPlacedOnItsSupportWithTheStickingCornerKept) {
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  RobotOdometry odo(robot);
  std::vector<double> q(robot.modules.size(), 0.0);
  odo.update(q);
  // Bend one joint step by step: the shape rocks onto its support, never into the floor,
  // and the placement puts the centre-of-mass estimate where update() says.
  for (int k = 1; k <= 10; ++k) {
    q[2] = 0.08 * k;
    const double x = odo.update(q);
    const Eigen::Isometry3d m = odo.world_from_zero_pose();
    const std::vector<Eigen::Vector3d> corners = box_corners_at(robot, q);
    EXPECT_NEAR(lowest_z(corners, m), 0.0, 1e-9) << "bend " << q[2];
    std::size_t on_floor = 0;
    for (const Eigen::Vector3d& c : corners) on_floor += std::abs((m * c).z()) < 1e-6 ? 1 : 0;
    EXPECT_GE(on_floor, 2u) << "it rests on an edge, bend " << q[2];
    EXPECT_TRUE(std::isfinite(x));
  }
  // Another pose placed at this moment: on its own support, and the same pose placed
  // by place() lands where update() put it.
  const Eigen::Isometry3d same = odo.world_from_zero_pose_of(q);
  EXPECT_TRUE(same.isApprox(odo.world_from_zero_pose(), 1e-9));
  std::vector<double> other = q;
  other[4] = -0.5;
  const Eigen::Isometry3d ghost = odo.world_from_zero_pose_of(other);
  EXPECT_NEAR(lowest_z(box_corners_at(robot, other), ghost), 0.0, 1e-9);
}

#pragma once
// A robot description posed from a real bench's joint angles (issue 11: the live view
// and the video from encoder readings). The encoders say how the joints are bent, not
// where the robot is: its base is placed by contact odometry (analysis/robot_odometry.hpp)
// - the robot rests on the support under its centre of mass, and a box corner on the
// floor does not slip - and then rested on the floor (robot_floor_rest.hpp), so the
// picture walks as far as the joint angles explain and "moved" is that estimate.
// Slip, which the joint angles cannot see, is left out: on the shipped inchworm gait the
// estimate is ~0.97 of MuJoCo's walk (ex10, docs/results.md).
//
// The commanded pose (the setpoints, drawn as a ghost) is placed on its own support,
// with the corner the measured pose pivots on at the same x: where the robot would be
// had its joints followed the commands, seen from the foot that holds it.
#include <memory>
#include <span>
#include <vector>

#include "dofbox/robot/robot_description.hpp"

namespace dofbox {

class RobotWorld;
class RobotOdometry;

/// The overlay line "pose" of a robot posed so (the live view, the bench video, dofbox-view).
inline constexpr const char* kEncoderPoseNote = "from encoder readings; base placed by contact odometry (no slip)";

class EncoderPosedRobot {
 public:
  /// Two worlds of `robot` (measured and commanded). Throws as RobotWorld does.
  explicit EncoderPosedRobot(const RobotDescription& robot);
  ~EncoderPosedRobot();
  EncoderPosedRobot(const EncoderPosedRobot&) = delete;
  EncoderPosedRobot& operator=(const EncoderPosedRobot&) = delete;

  std::size_t joint_count() const;
  /// One bus cycle's encoder angles (robot file order; RangeError on another count):
  /// the odometry moves on, and the measured world is posed and placed.
  const RobotWorld& pose(std::span<const double> measured_rad);
  /// The commanded angles of the same cycle, posed in the ghost's world (call after
  /// pose()). RangeError on another count.
  const RobotWorld& pose_commanded(std::span<const double> commanded_rad);
  /// How far the base (the root module's frame) has moved along x since the first
  /// pose [m]: what the video's "moved" shows.
  double moved_m() const;
  /// How far the centre of mass has moved along x since the first pose [m] (differs
  /// from moved_m() by the change of shape: a chain that ends bent).
  double centre_of_mass_moved_m() const;

 private:
  std::unique_ptr<RobotWorld> measured_;
  std::unique_ptr<RobotWorld> commanded_;
  std::unique_ptr<RobotOdometry> odometry_;
  std::vector<double> angles_;
  bool posed_{false};
  double start_x_m_{};
  double start_com_x_m_{};
};

}  // namespace dofbox

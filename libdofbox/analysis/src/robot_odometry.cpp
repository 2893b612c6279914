#include "dofbox/analysis/robot_odometry.hpp"

#include <cmath>

#include <fmt/format.h>

#include "dofbox/analysis/contact_odometry.hpp"
#include "dofbox/base/errors.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/robot/robot_kinematics.hpp"

namespace dofbox {
namespace {

// The plane's motion in 3D: the plane's x' = c x - s z, z' = s x + c z is a turn by
// -angle about +y (which takes x to -z).
Eigen::Isometry3d spatial(const WalkPlanePlacement& p, double x_offset_m) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = Eigen::AngleAxisd(-p.angle_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  m.translation() = Eigen::Vector3d(p.shift_x_m + x_offset_m, 0.0, p.lift_z_m);
  return m;
}

}  // namespace

RobotOdometry::RobotOdometry(const RobotDescription& robot)
    : robot_(robot),
      cg_height_m_(nominal_module_parameters().mechanics.centre_of_gravity_height_m),
      odometry_(std::make_unique<ContactOdometry>()) {
  if (robot_.modules.empty()) throw RangeError(fmt::format("RobotOdometry: robot '{}' has no modules", robot_.name));
}

RobotOdometry::~RobotOdometry() = default;
RobotOdometry::RobotOdometry(RobotOdometry&&) noexcept = default;
RobotOdometry& RobotOdometry::operator=(RobotOdometry&&) noexcept = default;

void RobotOdometry::shape(const std::vector<double>& q_rad, std::vector<WalkPlanePoint>& points,
                          WalkPlanePoint& com_xz) const {
  const std::vector<Eigen::Vector3d> corners = box_corners_at(robot_, q_rad);
  points.clear();
  for (const Eigen::Vector3d& c : corners) points.push_back({c.x(), c.z()});
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (const Eigen::Isometry3d& f : module_frames_at(robot_, q_rad)) com += f * Eigen::Vector3d(0, 0, cg_height_m_);
  com /= static_cast<double>(robot_.modules.size());
  com_xz = {com.x(), com.z()};
}

double RobotOdometry::update(const std::vector<double>& q_rad) {
  std::vector<WalkPlanePoint> points;
  WalkPlanePoint com;
  shape(q_rad, points, com);
  // The estimate starts at 0 (what ex10 records); the placement starts the centre of mass
  // at its x in the zero pose's frame, so a robot that starts flat stays where it stands.
  if (!started_) {
    started_ = true;
    x_offset_m_ = com.x_m;
  }
  return odometry_->update(points, com, 0.0);
}

double RobotOdometry::x_m() const { return odometry_->x_m(); }

Eigen::Isometry3d RobotOdometry::world_from_zero_pose() const { return spatial(odometry_->placement(), x_offset_m_); }

Eigen::Isometry3d RobotOdometry::world_from_zero_pose_of(const std::vector<double>& q_rad) const {
  std::vector<WalkPlanePoint> points;
  WalkPlanePoint com;
  shape(q_rad, points, com);
  return spatial(odometry_->place(points, com), x_offset_m_);
}

}  // namespace dofbox

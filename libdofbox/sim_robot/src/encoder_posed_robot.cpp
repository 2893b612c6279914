#include "dofbox/sim_robot/encoder_posed_robot.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/analysis/robot_odometry.hpp"
#include "dofbox/base/errors.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/sim_robot/robot_floor_rest.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

namespace dofbox {
namespace {

// The root's free joint at `motion` applied to where the model starts it (the zero
// pose's placement: the frame robot_kinematics.hpp and so the odometry work in).
void place_root(RobotWorld& world, const Eigen::Isometry3d& motion) {
  const mjModel* m = &world.model();
  mjData* d = &world.data();
  const int root = mj_name2id(m, mjOBJ_JOINT, "root");
  if (root < 0 || m->jnt_type[root] != mjJNT_FREE) return;
  const int a = m->jnt_qposadr[root];
  const Eigen::Vector3d p0(m->qpos0[a], m->qpos0[a + 1], m->qpos0[a + 2]);
  const Eigen::Quaterniond q0(m->qpos0[a + 3], m->qpos0[a + 4], m->qpos0[a + 5], m->qpos0[a + 6]);
  const Eigen::Vector3d p = motion * p0;
  const Eigen::Quaterniond q = Eigen::Quaterniond(motion.linear()) * q0;
  d->qpos[a] = p.x();
  d->qpos[a + 1] = p.y();
  d->qpos[a + 2] = p.z();
  d->qpos[a + 3] = q.w();
  d->qpos[a + 4] = q.x();
  d->qpos[a + 5] = q.y();
  d->qpos[a + 6] = q.z();
  mj_kinematics(m, d);  // rest_on_floor reads the geoms' placement
}

}  // namespace

EncoderPosedRobot::EncoderPosedRobot(const RobotDescription& robot)
    : measured_(std::make_unique<RobotWorld>(robot, nominal_module_parameters())),
      commanded_(std::make_unique<RobotWorld>(robot, nominal_module_parameters())),
      odometry_(std::make_unique<RobotOdometry>(robot)) {}

EncoderPosedRobot::~EncoderPosedRobot() = default;

std::size_t EncoderPosedRobot::joint_count() const { return measured_->joint_count(); }

const RobotWorld& EncoderPosedRobot::pose(std::span<const double> measured_rad) {
  if (measured_rad.size() != joint_count()) {
    throw RangeError(fmt::format("EncoderPosedRobot: {} joint angles for a robot of {} joints", measured_rad.size(),
                                 joint_count()));
  }
  angles_.assign(measured_rad.begin(), measured_rad.end());
  odometry_->update(angles_);
  measured_->set_joint_angles_rad(angles_);
  place_root(*measured_, odometry_->world_from_zero_pose());
  // The odometry's support is on z = 0 already; resting puts the box corners exactly on
  // the model's floor (its geoms are what is drawn).
  rest_on_floor(*measured_);
  if (!posed_) {
    posed_ = true;
    start_x_m_ = measured_->base_position_m().x();
    start_com_x_m_ = measured_->centre_of_mass_m().x();
  }
  return *measured_;
}

const RobotWorld& EncoderPosedRobot::pose_commanded(std::span<const double> commanded_rad) {
  if (commanded_rad.size() != joint_count()) {
    throw RangeError(fmt::format("EncoderPosedRobot: {} commanded angles for a robot of {} joints",
                                 commanded_rad.size(), joint_count()));
  }
  angles_.assign(commanded_rad.begin(), commanded_rad.end());
  commanded_->set_joint_angles_rad(angles_);
  place_root(*commanded_, odometry_->world_from_zero_pose_of(angles_));
  rest_on_floor(*commanded_);
  return *commanded_;
}

double EncoderPosedRobot::moved_m() const { return posed_ ? measured_->base_position_m().x() - start_x_m_ : 0.0; }

double EncoderPosedRobot::centre_of_mass_moved_m() const {
  return posed_ ? measured_->centre_of_mass_m().x() - start_com_x_m_ : 0.0;
}

}  // namespace dofbox

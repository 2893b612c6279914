#include "dofbox/analysis/gait_stride.hpp"
#include "dofbox/sim_robot/gait_playback.hpp"
#include "dofbox/sim_robot/robot_dynamics.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dofbox/robot/robot_gait.hpp"

namespace dofbox {
namespace {

constexpr double g_m_s2 = 9.81;

class RobotWorldTest : public ::testing::Test {
 protected:
  ModuleParameters module_ = nominal_module_parameters();
  RobotDescription inchworm_ = load_robot_description(robot_file("inchworm"));
  Gait wave_ = load_gait(gait_file("inchworm_wave"), inchworm_);
};

// Counts calls, to check the timing contract of the drive seam.
class CountingDrive final : public JointDrive {
 public:
  double torque_Nm(double, double, double dt_s) override {
    ++steps;
    last_dt_s = dt_s;
    return 0.0;
  }
  void tick() override { ticks_at_step.push_back(steps); }
  int steps = 0;
  double last_dt_s = 0.0;
  std::vector<int> ticks_at_step;
};

TEST_F(RobotWorldTest, DrivesTickAt264HzOnStepBoundaries) {
  RobotWorld world(inchworm_, module_);
  auto drive = std::make_unique<CountingDrive>();
  CountingDrive* counting = drive.get();
  world.set_drive(2, std::move(drive));
  int callbacks = 0;
  world.set_tick_callback([&](RobotWorld&) { ++callbacks; });
  world.step_for(1.0);
  EXPECT_EQ(world.step_count(), 1056);
  EXPECT_EQ(world.tick_count(), 264);
  EXPECT_EQ(callbacks, 264);
  EXPECT_EQ(counting->steps, 1056);
  EXPECT_DOUBLE_EQ(counting->last_dt_s, 1.0 / 1056.0);
  ASSERT_EQ(counting->ticks_at_step.size(), 264u);
  for (std::size_t k = 0; k < counting->ticks_at_step.size(); ++k) {
    EXPECT_EQ(counting->ticks_at_step[k], static_cast<int>(4 * k));  // before steps 0, 4, 8, ...
  }
  EXPECT_NEAR(world.time_s(), 1.0, 1e-9);
  EXPECT_THROW(world.set_drive(6, nullptr), RangeError);
}

TEST_F(RobotWorldTest, TorquePdDriveSamplesOnTicksAndLimitsTorque) {
  TorquePdDrive pd(TorquePdGains{5.0, 0.1, 1.0});
  pd.set_target_rad(0.1);
  EXPECT_DOUBLE_EQ(pd.torque_Nm(0.0, 0.0, 1e-3), 0.5);
  EXPECT_DOUBLE_EQ(pd.torque_Nm(0.05, 0.0, 1e-3), 0.5);  // held until the next tick
  pd.tick();
  EXPECT_DOUBLE_EQ(pd.torque_Nm(0.05, 1.0, 1e-3), 5.0 * 0.05 - 0.1);
  pd.set_target_rad(2.0);
  pd.tick();
  EXPECT_DOUBLE_EQ(pd.torque_Nm(0.0, 0.0, 1e-3), 1.0);  // handout 3.2.1: ~1 N m
  pd.set_target_rad(-2.0);
  pd.tick();
  EXPECT_DOUBLE_EQ(pd.torque_Nm(0.0, 0.0, 1e-3), -1.0);
  EXPECT_THROW(TorquePdDrive(TorquePdGains{-1.0, 0.1, 1.0}), RangeError);
  EXPECT_THROW(TorquePdDrive(TorquePdGains{1.0, 0.1, 0.0}), RangeError);
}

TEST_F(RobotWorldTest, PdHoldsAJointAngle) {
  RobotWorld world(inchworm_, module_);
  auto pd = std::make_unique<TorquePdDrive>();
  pd->set_target_rad(0.5);
  world.set_drive(0, std::move(pd));
  world.step_for(2.0);
  // Settled, the sampled PD's torque is kp (target - angle) - kd velocity, so the angle
  // sits below its target by torque / kp; that torque holds at least the weight of the
  // side the joint lifts (m1's main part, its statics in robot_dynamics.hpp), the floor
  // under the other side can only add to it. 1e-3 rad: kd x the settled velocity, and
  // the torque held from the last 264 Hz tick.
  const TorquePdGains gains;
  const double angle = world.joint_angle_rad(0);
  const double torque = world.joint_torque_Nm(0);
  EXPECT_NEAR(angle, 0.5 - (torque + gains.kd_Nm_s_per_rad * world.joint_velocity_rad_s(0)) / gains.kp_Nm_per_rad,
              1e-3);
  EXPECT_GE(torque, std::abs(gravity_hold_torque_Nm(world, 0, false)) - 1e-3);
  EXPECT_LE(torque, gains.max_torque_Nm);
  EXPECT_NEAR(world.joint_velocity_rad_s(0), 0.0, 0.05);
}

TEST_F(RobotWorldTest, DogStandsStillUnderZeroTargets) {
  const RobotDescription dog = load_robot_description(robot_file("dog"));
  RobotWorld world(dog, module_);
  for (std::size_t j = 0; j < world.joint_count(); ++j) world.set_drive(j, std::make_unique<TorquePdDrive>());
  const Eigen::Vector3d start = world.base_position_m();
  world.step_for(3.0);
  const Eigen::Vector3d end = world.base_position_m();
  EXPECT_NEAR(end.z(), start.z(), 0.01);  // legs carry the spine
  EXPECT_LT((end - start).head<2>().norm(), 0.01);
  EXPECT_NEAR(world.robot_mass_kg(), 6 * 0.180 + 5 * 0.006, 1e-12);
}

struct Walk {
  double base_dx_m;
  double com_dx_m;
  double com_dy_m;
};

Walk walk(const RobotDescription& robot, const ModuleParameters& module, const Gait& gait,
          GaitDirection direction, double seconds) {
  RobotWorld world(robot, module);
  play_gait_with_pd(world, gait, direction);
  world.step_for(2.0);  // blend in, settle into the rhythm
  const Eigen::Vector3d b0 = world.base_position_m();
  const Eigen::Vector3d c0 = world.centre_of_mass_m();
  world.step_for(seconds);
  const Eigen::Vector3d b1 = world.base_position_m();
  const Eigen::Vector3d c1 = world.centre_of_mass_m();
  return {b1.x() - b0.x(), c1.x() - c0.x(), c1.y() - c0.y()};
}

TEST_F(RobotWorldTest, TheWaveWalksTheStrideItsKinematicsPredict) {
  // Three whole periods each way against the no-slip stride of the commanded gait
  // (analysis/gait_stride.hpp, no simulation). Within 10 %: the prediction assumes the
  // commanded angles are reached and the corner on the floor does not move; the
  // stand-in PD lags its command and MuJoCo's soft contacts let a stance corner creep
  // (shared/notes/facts.md), each a few per cent of the stride.
  const double stride_m = no_slip_stride_m(inchworm_, wave_, GaitDirection::forwards);
  const double periods = 3.0;
  const Walk fwd = walk(inchworm_, module_, wave_, GaitDirection::forwards, periods * wave_.period_s);
  const Walk bwd = walk(inchworm_, module_, wave_, GaitDirection::backwards, periods * wave_.period_s);
  EXPECT_NEAR(fwd.com_dx_m / periods, stride_m, 0.1 * stride_m);
  EXPECT_NEAR(bwd.com_dx_m / periods, -stride_m, 0.1 * stride_m);
  // The base (m1) goes where the centre of mass goes, and the walk stays straight:
  // sideways less than a fifth of the way forwards.
  EXPECT_NEAR(fwd.base_dx_m, fwd.com_dx_m, 0.1 * stride_m);
  EXPECT_NEAR(bwd.base_dx_m, bwd.com_dx_m, 0.1 * stride_m);
  EXPECT_LT(std::abs(fwd.com_dy_m), 0.2 * std::abs(fwd.com_dx_m));
  EXPECT_LT(std::abs(bwd.com_dy_m), 0.2 * std::abs(bwd.com_dx_m));
}

TEST_F(RobotWorldTest, ContactForceOfAPayloadAtRestIsItsWeight) {
  MjcfOptions options;
  options.payload = PayloadOptions{};
  options.payload->mass_kg = 0.25;
  options.payload->centre_xy_m = {1.5, 0.0};  // far from the robot
  RobotWorld world(inchworm_, module_, options);
  world.step_for(0.5);
  const Eigen::Vector3d floor = world.contact_force_floor_on_payload_N();
  EXPECT_NEAR(floor.z(), 0.25 * g_m_s2, 0.25 * g_m_s2 * 1e-3);
  // Friction residue of the elliptic cone + noslip solver at rest (issue 10's contacts):
  // measured 0.032 N in x and y after 0.5 s, 1.3 % of the weight; bounded at 2 %.
  EXPECT_NEAR(floor.x(), 0.0, 0.02 * 0.25 * g_m_s2);
  EXPECT_NEAR(floor.y(), 0.0, 0.02 * 0.25 * g_m_s2);
  EXPECT_TRUE(world.contact_force_robot_on_payload_N().isZero());
  EXPECT_NEAR(world.payload_position_m().x(), 1.5, 1e-6);
  EXPECT_NEAR(world.payload_position_m().z(), 0.03, 1e-3);
}

TEST_F(RobotWorldTest, InchwormPushesAPayloadWithMoreThan1N) {
  // 0.2 kg with friction 0.6 needs mu m g = 1.18 N to slide (handout 5.5: >= 1 N).
  MjcfOptions options;
  options.payload = PayloadOptions{};
  options.payload->mass_kg = 0.2;
  options.payload->friction = 0.6;
  options.payload->size_m = {0.08, 0.12, 0.06};
  options.payload->centre_xy_m = {0.585 + 0.04 + 0.005, 0.0225};  // just ahead of the head
  RobotWorld world(inchworm_, module_, options);
  play_gait_with_pd(world, wave_, GaitDirection::forwards);
  const double dt = world.timestep_s();
  const Eigen::Vector3d p0 = world.payload_position_m();
  double impulse_robot_N_s = 0.0;
  double impulse_floor_N_s = 0.0;
  double peak_push_N = 0.0;
  double push_time_s = 0.0;
  double peak_time_s = 0.0;
  const int payload_dof = world.model().jnt_dofadr[mj_name2id(&world.model(), mjOBJ_JOINT, "payload")];
  const double v0 = world.data().qvel[payload_dof];
  const double seconds = 20.0;
  const auto steps = static_cast<long>(std::lround(seconds / dt));
  for (long i = 0; i < steps; ++i) {
    world.step();
    const double fr = world.contact_force_robot_on_payload_N().x();
    impulse_robot_N_s += fr * dt;
    impulse_floor_N_s += world.contact_force_floor_on_payload_N().x() * dt;
    if (fr > peak_push_N) {
      peak_push_N = fr;
      peak_time_s = world.time_s();
    }
    if (fr > 0.0) push_time_s += dt;
  }
  const double v1 = world.data().qvel[payload_dof];
  const Eigen::Vector3d p1 = world.payload_position_m();
  std::cout << "push: payload moved " << (p1.x() - p0.x()) * 1e3 << " mm, robot impulse " << impulse_robot_N_s
            << " N s, floor impulse " << impulse_floor_N_s << " N s, in contact " << push_time_s
            << " s, mean push in contact " << impulse_robot_N_s / push_time_s << " N, peak " << peak_push_N
            << " N at t = " << peak_time_s << " s\n";
  EXPECT_GT(p1.x() - p0.x(), 0.05);         // it moved
  EXPECT_GT(push_time_s, 2.0);              // the contact force was seen
  EXPECT_GT(peak_push_N, 1.0);
  // Newton: the contact forces read back are the ones that moved the payload.
  EXPECT_NEAR(impulse_robot_N_s + impulse_floor_N_s, 0.2 * (v1 - v0), 0.01);
  // While sliding the push equals the floor's friction mu m g = 1.18 N.
  EXPECT_GT(impulse_robot_N_s / push_time_s, 0.5);
}

}  // namespace
}  // namespace dofbox

// A real robot's base placed by contact odometry (issue 11): the shipped inchworm gait
// walked in MuJoCo (every joint a full simulated module), its joint angles - what the
// encoders read - played through EncoderPosedRobot, and the distance it reports compared
// with the distance MuJoCo's robot walked.
#include "dofbox/sim_robot/encoder_posed_robot.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/robot/robot_gait.hpp"
#include "dofbox/sim_robot/gait_playback.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

using namespace dofbox;

namespace {

std::vector<double> joint_angles(const RobotWorld& w) {
  std::vector<double> q(w.joint_count());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = w.joint_angle_rad(j);
  return q;
}

// The lowest box corner of the robot in `w` [m] and whether any lies below `floor_m`.
double lowest_corner_m(const RobotWorld& w) {
  const mjModel* m = &w.model();
  const mjData* d = &w.data();
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0 || m->geom_type[g] != mjGEOM_BOX) continue;
    const double* p = d->geom_xpos + 3 * g;
    const double* r = d->geom_xmat + 9 * g;
    const double* h = m->geom_size + 3 * g;
    for (int c = 0; c < 8; ++c) {
      const double l[3] = {(c & 1) ? h[0] : -h[0], (c & 2) ? h[1] : -h[1], (c & 4) ? h[2] : -h[2]};
      lowest = std::min(lowest, p[2] + r[6] * l[0] + r[7] * l[1] + r[8] * l[2]);
    }
  }
  return lowest;
}

}  // namespace

TEST(EncoderPosedRobot, TheZeroPoseStandsWhereTheModelStartsIt) {
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  EncoderPosedRobot posed(robot);
  RobotWorld start(robot, nominal_module_parameters());
  const std::vector<double> zero(posed.joint_count(), 0.0);
  const RobotWorld& w = posed.pose(zero);
  // Where the model starts it, lowered onto the floor (the MJCF starts it a hair above).
  const Eigen::Vector3d offset = w.base_position_m() - start.base_position_m();
  EXPECT_NEAR(offset.x(), 0.0, 1e-9);
  EXPECT_NEAR(offset.y(), 0.0, 1e-9);
  EXPECT_NEAR(offset.z(), 0.0, 1e-3);
  for (int k = 0; k < 5; ++k) posed.pose(zero);
  EXPECT_NEAR(posed.moved_m(), 0.0, 1e-12) << "a shape that does not change has not walked";
  EXPECT_NEAR(lowest_corner_m(w), 0.0, 1e-9) << "on the floor (z = 0)";
  // The commanded pose equal to the measured one is drawn on it (the ghost covers it).
  const RobotWorld& ghost = posed.pose_commanded(zero);
  for (int i = 0; i < w.model().nq; ++i) EXPECT_NEAR(ghost.data().qpos[i], w.data().qpos[i], 1e-9) << "qpos " << i;
}

TEST(EncoderPosedRobot, RefusesAnotherNumberOfAngles) {
  EncoderPosedRobot posed(load_robot_description(robot_file("inchworm")));
  EXPECT_THROW(posed.pose(std::vector<double>(3, 0.0)), RangeError);
  posed.pose(std::vector<double>(posed.joint_count(), 0.0));
  EXPECT_THROW(posed.pose_commanded(std::vector<double>(7, 0.0)), RangeError);
}

TEST(EncoderPosedRobot, TheShippedGaitsJointAnglesWalkTheBaseAsFarAsMuJoCoWalksTheRobot) {
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  const Gait gait = load_gait(gait_file("inchworm_wave"), robot);
  for (const GaitDirection direction : {GaitDirection::forwards, GaitDirection::backwards}) {
    ModuleDrivenWorld sim = make_module_driven_world(robot, nominal_module_parameters());
    play_gait_with_modules(sim, gait, direction);
    RobotWorld& w = *sim.world;
    w.step_for(gait.period_s);  // the blend-in period, not counted (as ex10)
    EncoderPosedRobot posed(robot);
    posed.pose(joint_angles(w));
    const double x0 = w.base_position_m().x();
    // 5 periods, posed at 100 Hz (a bus cycle rate of the real bench: 84-148 Hz).
    const int steps_per_pose = static_cast<int>(std::lround(0.01 / w.timestep_s()));
    double worst_floor_m = 0.0;
    for (double t = 0.0; t < 5 * gait.period_s; t += steps_per_pose * w.timestep_s()) {
      for (int k = 0; k < steps_per_pose; ++k) w.step();
      const RobotWorld& p = posed.pose(joint_angles(w));
      worst_floor_m = std::max(worst_floor_m, std::abs(lowest_corner_m(p)));
    }
    const double walked = w.base_position_m().x() - x0;
    const double estimated = posed.moved_m();
    std::printf("%s: MuJoCo's base walked %+.1f mm, the encoder-posed base %+.1f mm (ratio %.2f)\n",
                direction == GaitDirection::forwards ? "forwards" : "backwards", walked * 1e3, estimated * 1e3,
                estimated / walked);
    // MuJoCo's robot crawls ~19 mm per period; the posed one must go the same way by a
    // similar distance. Tolerance: 0.6 .. 1.4 of MuJoCo's walk. The no-slip estimate
    // leaves out the feet's slip and the dynamics (ex10 over 27 periods: 0.97), and over
    // 5 periods the start and end poses, where the base and the centre of mass differ,
    // weigh more; a wrong anchor or sign shows as 0 or a negative ratio.
    ASSERT_GT(std::abs(walked), 0.05) << "MuJoCo's robot should walk ~95 mm in 5 periods";
    EXPECT_GT(estimated / walked, 0.6);
    EXPECT_LT(estimated / walked, 1.4);
    EXPECT_LT(worst_floor_m, 1e-9) << "every pose stands on the floor";
  }
}

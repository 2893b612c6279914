// Torques of the simulated robot: the hold torques of the two sides of a joint add up
// to the whole robot's gravity torque about it, and inverse dynamics of a resting
// robot is consistent with MuJoCo's forward dynamics, contacts included.
#include "dofbox/sim_robot/robot_dynamics.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dofbox/module/module_load.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/sim_robot/robot_geometry.hpp"

using namespace dofbox;

TEST(RobotDynamics, HoldTorquesOfBothSidesAddUpToTheWholeRobotsGravityTorque) {
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  RobotWorld world(robot, nominal_module_parameters());
  world.set_joint_angles_rad({0.2, -0.3, 0.4, 0.1, -0.2, 0.3});
  compute_forward(world);
  const double M = world.robot_mass_kg();
  const Eigen::Vector3d com = world.centre_of_mass_m();
  for (std::size_t k = 0; k < world.joint_count(); ++k) {
    const double both = gravity_hold_torque_Nm(world, k, true) + gravity_hold_torque_Nm(world, k, false);
    // Every hinge of the planar chain turns about world +/-y: the whole weight's torque
    // about a hinge is M g times the horizontal lever of the centre of mass.
    const double lever = com.x() - joint_anchor_m(world, k).x();
    EXPECT_NEAR(std::abs(both), std::abs(lever) * M * kGravity_m_s2, 1e-9) << "joint " << k;
  }
  EXPECT_THROW(gravity_hold_torque_Nm(world, 6, true), RangeError);
}

TEST(RobotDynamics, CantileverTorqueOfAStraightChainIsItsWeightTimesItsLevers) {
  // The inchworm flat: the distal side of hinge k (module k + 1's, counting from 1) is
  // modules k + 2 ... 6 and the male connectors between them. By hand, from the design
  // data alone (handout 3.2.1): module n's base lies at (n - 1) x spacing, its hinge at
  // base + hinge height, its centre of gravity at base + cg; the connector joining n and
  // n + 1 sits on n's output square, on n's hinge. Torque = g x sum(mass x lever).
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  const ModuleParameters module = nominal_module_parameters();
  RobotWorld world(robot, module);
  compute_forward(world);
  const double spacing = module.mechanics.connector_spacing_m;
  const double hinge = robot.geometry.hinge_height_m;
  const double cg = module.mechanics.centre_of_gravity_height_m;
  const std::size_t n_modules = robot.modules.size();
  for (std::size_t k = 0; k + 1 < n_modules; ++k) {
    double moment_kg_m = 0.0;
    for (std::size_t n = k + 2; n <= n_modules; ++n) {  // distal modules, counted from 1
      moment_kg_m += module.mechanics.mass_kg * (double(n - k - 2) * spacing + spacing - hinge + cg);
    }
    for (std::size_t n = k + 1; n < n_modules; ++n) {  // the connector on module n's hinge
      moment_kg_m += module.mechanics.male_connector_mass_kg * double(n - k - 1) * spacing;
    }
    const double expected_Nm = kGravity_m_s2 * moment_kg_m;
    // Exact up to the connector's place on its square (+/- half a width, 6 g each) and
    // the output plate's, both on the hinge's vertical: 1e-3 N m covers them.
    EXPECT_NEAR(std::abs(gravity_hold_torque_Nm(world, k, true)), expected_Nm, 1e-3) << "hinge of module " << k + 1;
  }
  EXPECT_NEAR(gravity_hold_torque_Nm(world, 5, true), 0.0, 1e-9) << "nothing beyond m6's hinge but its own end";
}

TEST(RobotDynamics, PlannedInverseDynamicsOfTheSimulatedMotionReturnsTheAppliedTorques) {
  // Consistency of the floating-base inverse dynamics with MuJoCo's forward dynamics,
  // contacts included: a robot on the floor under constant joint torques; "planned" =
  // the state and the accelerations the forward dynamics gives, so the joint torques
  // must come back (the contact forces' signs and the base's solve are what is tested).
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  RobotWorld world(robot, nominal_module_parameters());
  // m6's joint moves no link: a torque on it drives it onto its limit, and the limit's
  // force is a constraint the inverse dynamics leaves out (it plans free joints), so 0.
  const std::vector<double> applied{0.05, -0.03, 0.02, 0.04, -0.05, 0.0};
  for (std::size_t j = 0; j < world.joint_count(); ++j) world.set_drive(j, std::make_unique<ConstantTorqueDrive>(applied[j]));
  world.step_for(1.0);
  PlannedInverseDynamics inverse(world);
  const mjModel& m = world.model();
  mjData* d = mj_makeData(&m);
  for (int k = 0; k < 4000; ++k) {  // until a contact is found (the robot may bounce)
    mj_copyData(d, &m, &world.data());
    mj_forward(&m, d);
    if (d->ncon > 0) break;
    world.step();
  }
  ASSERT_GT(d->ncon, 0) << "the robot stands on the floor";
  std::vector<double> q, qd, qdd;
  for (std::size_t j = 0; j < world.joint_count(); ++j) {
    const int jid = mj_name2id(&m, mjOBJ_JOINT, robot.modules[j].name.c_str());
    q.push_back(d->qpos[m.jnt_qposadr[jid]]);
    qd.push_back(d->qvel[m.jnt_dofadr[jid]]);
    qdd.push_back(d->qacc[m.jnt_dofadr[jid]]);
  }
  mj_deleteData(d);
  const std::vector<double> tau = inverse.torques_Nm(world, q, qd, qdd);
  ASSERT_EQ(tau.size(), world.joint_count());
  for (std::size_t j = 0; j < tau.size(); ++j) EXPECT_NEAR(tau[j], applied[j], 1e-6) << "joint " << j;
  // Another planned acceleration needs other torques: the plan matters.
  std::vector<double> faster = qdd;
  faster[2] += 5.0;
  const std::vector<double> other = inverse.torques_Nm(world, q, qd, faster);
  EXPECT_GT(std::abs(other[2] - tau[2]), 1e-3);
  const std::vector<double> zero(world.joint_count(), 0.0);
  EXPECT_THROW(inverse.torques_Nm(world, std::vector<double>(3, 0.0), zero, zero), RangeError);
}

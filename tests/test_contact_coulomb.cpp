// Contacts that obey Coulomb (issue 10, item 3) and a frictionless floor (item 8), with the
// project's own MJCF (robot_mjcf(), default MjcfOptions): a payload box resting on the
// floor, far from the robot, under a constant horizontal push of a fraction of mu m g.
// Below mu m g it must stick (< 1 mm in 10 s at 95 %), above it must slide (105 %).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dofbox/robot/robot_gait.hpp"
#include "dofbox/sim_robot/gait_playback.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

namespace dofbox {
namespace {

constexpr double kG = 9.81;  // the MJCF's gravity

struct PushResult {
  double displacement_m{};
  double max_normal_N{};
};

// Settles 1 s, then pushes the payload along +x with `fraction` mu m g for 10 s at its
// centre of mass (tipping needs F h / 2 > m g w / 2: not for this 80 x 150 x 80 mm box).
PushResult push_payload(double fraction, const MjcfOptions& base = {}) {
  const ModuleParameters module = nominal_module_parameters();
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  MjcfOptions options = base;
  PayloadOptions p;
  p.mass_kg = 2.42;  // the mass that crept in the old ex11 (issue 10)
  p.size_m = {0.08, 0.15, 0.08};
  p.centre_xy_m = {1.5, 1.0};  // far from the robot: only the floor touches it
  p.friction = 0.6;
  options.payload = p;
  RobotWorld world(robot, module, options);
  const mjModel& m = world.model();
  mjData& d = world.data();
  const int body = mj_name2id(&m, mjOBJ_BODY, "payload");
  EXPECT_GE(body, 0);
  world.step_for(1.0);
  const double x0 = world.payload_position_m().x();
  d.xfrc_applied[6 * body + 0] = fraction * p.friction * p.mass_kg * kG;
  PushResult r;
  const long steps = std::lround(10.0 / world.timestep_s());
  for (long i = 0; i < steps; ++i) {
    world.step();
    r.max_normal_N = std::max(r.max_normal_N, std::abs(world.contact_force_floor_on_payload_N().z()));
  }
  r.displacement_m = world.payload_position_m().x() - x0;
  return r;
}

TEST(ContactCoulomb, BoxSticksAt95PercentOfMuMgAndSlidesAt105) {
  const PushResult stick = push_payload(0.95);
  // Measured 0.007 mm in 10 s (0.001 / 0.001 mm at 20 / 50 %; slides ~20 m at 105 %). The
  // 4.06 mm of session 3 was the payload's 8-vertex mesh on the floor: MuJoCo 2.2.2 gives
  // a mesh on a plane 3 contacts, and the push's tilting moment loads them so unevenly
  // that one reaches its own friction cone; a steady creep of 0.41 mm/s, not a settling
  // (impratio 10-100, noslip 10-100 and noslip_tolerance 1e-10 alike; pushed at the floor,
  // without the moment, 0.57 mm). The floor now touches a primitive box (4 corners).
  EXPECT_LT(std::abs(stick.displacement_m), 1e-3) << "creep at 0.95 mu m g: " << stick.displacement_m * 1e3 << " mm";
  // The floor carries the box's weight (peaks of the tilt the push makes: +5 %).
  EXPECT_NEAR(stick.max_normal_N, 2.42 * kG, 0.10 * 2.42 * kG);
  const PushResult slide = push_payload(1.05);
  // Sliding at 1.05 mu m g accelerates at 0.05 mu g = 0.29 m/s^2: ~15 m in 10 s; ask for 1 m.
  EXPECT_GT(slide.displacement_m, 1.0) << "at 1.05 mu m g the box must slide";
}

TEST(ContactCoulomb, PayloadTouchesTheFloorWithABoxAndTheRobotWithAMesh) {
  // Why the payload has two geoms (robot_mjcf.hpp): the floor's contacts with it are the
  // box's four corners, and the mesh (no phantom box-box contacts) meets only the robot.
  const ModuleParameters module = nominal_module_parameters();
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  MjcfOptions options;
  PayloadOptions p;
  p.mass_kg = 1.0;
  p.centre_xy_m = {1.5, 1.0};
  options.payload = p;
  RobotWorld world(robot, module, options);
  world.step_for(0.5);
  const mjModel& m = world.model();
  const mjData& d = world.data();
  const int box = mj_name2id(&m, mjOBJ_GEOM, "payload_floor");
  const int mesh = mj_name2id(&m, mjOBJ_GEOM, "payload");
  ASSERT_GE(box, 0);
  ASSERT_GE(mesh, 0);
  EXPECT_EQ(m.geom_type[box], mjGEOM_BOX);
  EXPECT_EQ(m.geom_type[mesh], mjGEOM_MESH);
  int box_floor = 0;
  for (int c = 0; c < d.ncon; ++c) {
    const int g1 = d.contact[c].geom1, g2 = d.contact[c].geom2;
    EXPECT_TRUE(g1 != mesh && g2 != mesh) << "the mesh must not touch the floor";
    if (g1 == box || g2 == box) ++box_floor;
  }
  EXPECT_EQ(box_floor, 4) << "a box on a plane: its four bottom corners";
}

TEST(ContactCoulomb, TheOldSoftContactsCrept) {
  // The same box with the contact settings before issue 10 (pyramidal cone, no noslip,
  // impratio 1): it creeps several millimetres at 95 % (facts.md: 52 mm). Shows that the
  // test above measures the settings, not a box that cannot move.
  MjcfOptions old;
  old.elliptic_cone = false;
  old.impratio = 1.0;
  old.noslip_iterations = 0;
  EXPECT_GT(push_payload(0.95, old).displacement_m, 5e-3);
}

// Not a check: the table behind the chosen settings (run with
// --gtest_also_run_disabled_tests --gtest_filter='*Explore*').
TEST(ContactCoulomb, DISABLED_ExploreSettings) {
  // Session 3's table (with the payload's mesh on the floor), mm in 10 s at 20/50/95/105 %:
  // pyramidal impratio 1 noslip 0: 1.36 3.48 186 slides; elliptic 10/10: 0.001 0.003 4.06
  // slides; 3.8-4.1 mm at 95 % for impratio 10-100 and noslip 10-50.
  struct Case { bool elliptic; double impratio; int noslip; };
  for (const Case c : {Case{false, 1, 0}, Case{true, 10, 10}, Case{true, 10, 50}, Case{true, 30, 10},
                       Case{true, 30, 50}, Case{true, 100, 10}, Case{true, 100, 50}, Case{false, 1, 50}}) {
    MjcfOptions o;
    o.elliptic_cone = c.elliptic;
    o.impratio = c.impratio;
    o.noslip_iterations = c.noslip;
    std::printf("%s impratio %g noslip %d:", c.elliptic ? "elliptic" : "pyramidal", c.impratio, c.noslip);
    for (double f : {0.2, 0.5, 0.95, 1.05}) std::printf(" %.3f", push_payload(f, o).displacement_m * 1e3);
    std::printf(" mm\n");
  }
}

TEST(ContactCoulomb, MjcfCarriesTheSettingsAndRefusesBadOnes) {
  const ModuleParameters module = nominal_module_parameters();
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  const std::string xml = robot_mjcf(robot, module);
  EXPECT_NE(xml.find("cone=\"elliptic\" impratio=\"10\" noslip_iterations=\"10\""), std::string::npos) << xml;
  MjcfOptions bad;
  bad.impratio = 0.5;
  EXPECT_THROW(robot_mjcf(robot, module, bad), RangeError);
  bad = {};
  bad.noslip_iterations = -1;
  EXPECT_THROW(robot_mjcf(robot, module, bad), RangeError);
}

// Robot and floor frictionless: contacts carry normal forces only (condim 1), the weight
// is carried with sane forces (the pyramidal cone clamped friction 0 to 1e-5 and gave
// normal forces ~3e4 N) and the robot cannot walk, while with friction 0.6 it does.
double walk_with_pd(double floor_friction, double* max_normal_N) {
  const ModuleParameters module = nominal_module_parameters();
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  const Gait gait = load_gait(gait_file("inchworm_wave"), robot);
  MjcfOptions options;
  options.floor_friction = floor_friction;
  RobotWorld world(robot, module, options);
  const mjModel& m = world.model();
  for (int g = 0; g < m.ngeom; ++g) {
    const bool collides = m.geom_contype[g] != 0 || m.geom_conaffinity[g] != 0;  // not a draw-only geom
    if (floor_friction == 0 && collides) {
      EXPECT_EQ(m.geom_condim[g], 1) << "geom " << g;
    }
  }
  play_gait_with_pd(world, gait, GaitDirection::forwards);
  // The centre of mass: with no horizontal external force it cannot move, whatever the
  // shape does (the base module alone moves back and forth as the chain bends).
  const double x0 = world.centre_of_mass_m().x();
  *max_normal_N = 0;
  const long steps = std::lround(6.0 / world.timestep_s());
  for (long i = 0; i < steps; ++i) {
    world.step();
    const mjData& d = world.data();
    double total = 0;
    for (int c = 0; c < d.ncon; ++c) {
      mjtNum f[6];
      mj_contactForce(&m, &d, c, f);
      total += f[0];
    }
    *max_normal_N = std::max(*max_normal_N, total);
  }
  return world.centre_of_mass_m().x() - x0;
}

TEST(ContactCoulomb, ZeroFloorFrictionIsFrictionless) {
  double normal_frictionless = 0, normal_friction = 0;
  const double still = walk_with_pd(0.0, &normal_frictionless);
  const double walked = walk_with_pd(0.6, &normal_friction);
  EXPECT_LT(std::abs(still), 0.005) << "a frictionless robot cannot walk: " << still * 1e3 << " mm";
  EXPECT_GT(walked, 0.03) << "with friction it walks: " << walked * 1e3 << " mm";
  const double weight_N = 6 * 0.18 * kG;
  EXPECT_LT(normal_frictionless, 20 * weight_N) << "sane normal forces";
  EXPECT_GT(normal_frictionless, 0.5 * weight_N);
}

}  // namespace
}  // namespace dofbox

#pragma once
// MJCF (MuJoCo XML) text for a robot description: one MuJoCo body per module part,
// a hinge per module, a floor, optionally a payload to push.
//
// What the generated model contains (MuJoCo 2.2.2; see shared/notes/facts.md):
//   * per module: body `<name>_main` with the box geom 45 x 45 x 135 mm (handout 3.2.1)
//     and body `<name>_output` (the flange, no geom), joined by hinge `<name>` about
//     joint_sign * module x, limited to +/- range_rad (handout: +/- 90 deg), with armature.
//     Mass: 180 g per module (handout 3.2.1), of which output_part_mass_kg sits at the
//     flange and the rest in the main part, placed so that the module's centre of gravity
//     is 70 mm up its length (handout 3.2.1) in the zero pose. The inertia of the main
//     part is that of a uniform 45 x 45 x 135 mm box (assumption).
//   * one 6 g double male connector per connection (handout 3.2.1, 3.2.7), a point-like
//     welded body, when connector_masses is set.
//   * the kinematic root: the root module's main part, with a free joint `root`.
//   * robot geoms collide with the floor and the payload, never with each other
//     (contype 1 / conaffinity 2; floor contype 2 / conaffinity 3; payload below).
//   * stiff contacts, solref = "contact_time_constant_s 1" (default 0.004 s, facts.md);
//     Coulomb friction: elliptic cone, impratio 10, 10 noslip iterations (MjcfOptions).
//   * timestep = 1 / (tick_rate_Hz * steps_per_tick): 1/1056 s by default, so the 264 Hz
//     firmware tick (handout 5.4.2) falls on a step boundary.
//   * motors: one `motor` actuator per joint, named like the joint, gear 1, no control
//     limit: ctrl is the joint torque [N m]; the drive (see robot_world.hpp) owns the
//     torque limit. Actuator i drives module i of the description.
//   * payload (optional): body `payload` with a free joint, explicit mass and uniform-box
//     inertia, and two geoms of the same box, both priority 1 so the payload's friction
//     rules its contacts: `payload`, an 8-vertex convex mesh that touches only the robot
//     (facts.md: box-box contact gave phantom deep contacts), and `payload_floor`, a
//     primitive box that touches only the floor (a mesh on a plane gets 3 contacts and
//     creeps under a push below mu m g; the box gets 4 and sticks: robot_mjcf.cpp).
#include <optional>
#include <string>

#include <Eigen/Core>

#include "dofbox/module/module_parameters.hpp"
#include "dofbox/robot/robot_description.hpp"

namespace dofbox {

struct PayloadOptions {
  double mass_kg{0.2};
  Eigen::Vector3d size_m{0.10, 0.10, 0.06};   // full edge lengths x, y, z
  Eigen::Vector2d centre_xy_m{0.8, 0.0};      // rests on the floor at this x, y
  /// Sliding friction coefficient of every contact of the payload (floor and robot): the
  /// payload geom has priority 1, so MuJoCo takes its friction, not the larger of the two.
  /// 0: frictionless (condim 1), as floor_friction.
  double friction{0.6};
};

struct MjcfOptions {
  int steps_per_tick{4};                  // physics steps per firmware tick (264 Hz)
  /// Sliding friction, robot and floor (facts.md). 0 means frictionless: the robot's and
  /// the floor's geoms get condim 1 (normal force only), as MuJoCo would otherwise clamp
  /// 0 to 1e-5 and, with the pyramidal cone, solve an ill-conditioned problem.
  double floor_friction{0.6};
  double contact_time_constant_s{0.004};  // solref[0]; >= 2 timesteps
  double contact_damping_ratio{1.0};      // solref[1]
  /// Coulomb friction (issue 10): MuJoCo's soft contacts let a box creep under a steady
  /// push below mu m g (default pyramidal cone: 52 mm in 10 s at 95 %, facts.md). The
  /// elliptic cone with impratio 10 (friction ~10x stiffer than the normal) and 10
  /// noslip iterations (a post-pass that removes the remaining slip of sticking
  /// contacts) hold a box at 95 % of mu m g to < 1 mm in 10 s and let it slide at 105 %
  /// (tests/test_contact_coulomb.cpp).
  bool elliptic_cone{true};               // <option cone="elliptic">, else "pyramidal"
  double impratio{10.0};                  // <option impratio>, >= 1
  int noslip_iterations{10};              // <option noslip_iterations>, >= 0
  /// Joint armature [kg m^2]. 0.001 keeps a 264 Hz PD stable (facts.md). The motor's
  /// reflected inertia (J_rotor + J_gear) r^2 = 0.0114 kg m^2 is NOT included: a drive
  /// that models the motor carries it itself; see reflected_motor_inertia_kg_m2().
  double armature_kg_m2{0.001};
  double joint_damping_Nm_s_per_rad{0.0};
  /// Mass of the output flange (the frame's 2nd part with its female connectors);
  /// assumption: 15 g of the module's 180 g.
  double output_part_mass_kg{0.015};
  bool connector_masses{true};            // 6 g male connector per connection
  double drop_height_m{0.0005};           // gap under the lowest box corner at t = 0
  std::optional<PayloadOptions> payload;
};

/// (J_rotor + J_gear) * r^2 [kg m^2]: the motor's inertia as seen at the joint.
double reflected_motor_inertia_kg_m2(const ModuleParameters& module);

/// Physics timestep of a model generated with `options` [s].
double mjcf_timestep_s(const ModuleParameters& module, const MjcfOptions& options);

/// Total mass the generated model will have, payload excluded [kg].
double robot_mass_kg(const RobotDescription& robot, const ModuleParameters& module,
                     const MjcfOptions& options);

/// The MJCF text. Throws RangeError on options out of range (steps_per_tick < 1,
/// contact time constant below two timesteps, negative masses or friction, impratio < 1,
/// negative noslip_iterations).
std::string robot_mjcf(const RobotDescription& robot, const ModuleParameters& module,
                       const MjcfOptions& options = {});

}  // namespace dofbox

// rest_on_floor (issue 11, a real bench's poses): checked against MuJoCo's own
// collision detection, not against the corner arithmetic it uses.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dofbox/module/module_parameters.hpp"
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/sim_robot/robot_floor_rest.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

using namespace dofbox;

namespace {
// The deepest penetration MuJoCo finds after mj_forward (positive: into the floor) and
// whether any contact exists within 1 mm.
double deepest_penetration_m(const RobotWorld& w) {
  double deepest = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < w.data().ncon; ++i) deepest = std::max(deepest, -w.data().contact[i].dist);
  return deepest;
}
}  // namespace

TEST(RestOnFloor, ABentChainStandsOnTheFloorNotInIt) {
  RobotWorld w(load_robot_description(robot_file("inchworm")), nominal_module_parameters());
  // The second joint bent 46 deg one way or the other: one of them takes the far end
  // of the chain under the floor (the base is held where it was made).
  std::vector<double> bent(w.joint_count(), 0.0);
  for (double sign : {-1.0, 1.0}) {
    bent[1] = sign * 0.8;
    w.set_joint_angles_rad(bent);
    if (deepest_penetration_m(w) > 0.01) break;
  }
  ASSERT_GT(deepest_penetration_m(w), 0.01) << "the bent pose should reach under the floor before resting";
  const double dz = rest_on_floor(w);
  EXPECT_GT(dz, 0.01);
  EXPECT_LT(deepest_penetration_m(w), 1e-6);  // nothing inside the floor any more
  EXPECT_GT(w.data().ncon, 0);                 // and something still touches it
  EXPECT_NEAR(rest_on_floor(w), 0.0, 1e-9);    // resting again changes nothing
}

#include "dofbox/sim_robot/robot_mjcf.hpp"

#include <cmath>
#include <memory>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dofbox/sim_robot/robot_world.hpp"

namespace dofbox {
namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

double body_mass_sum(const mjModel& m) {
  double mass = 0.0;
  for (int b = 1; b < m.nbody; ++b) mass += m.body_mass[b];
  return mass;
}

class RobotMjcf : public ::testing::Test {
 protected:
  ModuleParameters module_ = nominal_module_parameters();
  RobotDescription inchworm_ = load_robot_description(robot_file("inchworm"));
  RobotDescription dog_ = load_robot_description(robot_file("dog"));
};

TEST_F(RobotMjcf, BothDesignsCompileWithTheKitMass) {
  for (const RobotDescription* robot : {&inchworm_, &dog_}) {
    MjcfOptions options;
    ModelPtr model(load_mjcf_model(robot_mjcf(*robot, module_, options)));
    // 6 modules of 180 g (handout 3.2.1) + one 6 g male connector per connection.
    EXPECT_NEAR(body_mass_sum(*model), 6 * 0.180 + 5 * 0.006, 1e-12) << robot->name;
    EXPECT_NEAR(robot_mass_kg(*robot, module_, options), 6 * 0.180 + 5 * 0.006, 1e-12);
    options.connector_masses = false;
    ModelPtr bare(load_mjcf_model(robot_mjcf(*robot, module_, options)));
    EXPECT_NEAR(body_mass_sum(*bare), 6 * 0.180, 1e-12) << robot->name;
    EXPECT_EQ(model->nu, 6);
    EXPECT_EQ(model->njnt, 7);  // free root + 6 hinges
  }
}

TEST_F(RobotMjcf, TimestepLandsOnTheFirmwareTick) {
  ModelPtr model(load_mjcf_model(robot_mjcf(inchworm_, module_)));
  EXPECT_NEAR(model->opt.timestep, 1.0 / 1056.0, 1e-15);
  EXPECT_NEAR(4 * model->opt.timestep * 264.0, 1.0, 1e-12);
  MjcfOptions eight;
  eight.steps_per_tick = 8;
  ModelPtr fine(load_mjcf_model(robot_mjcf(inchworm_, module_, eight)));
  EXPECT_NEAR(fine->opt.timestep, 1.0 / 2112.0, 1e-15);
  EXPECT_DOUBLE_EQ(mjcf_timestep_s(module_, eight), 1.0 / 2112.0);
}

TEST_F(RobotMjcf, HingesAreLimitedWithArmatureAndContactsAreStiff) {
  ModelPtr model(load_mjcf_model(robot_mjcf(inchworm_, module_)));
  for (const RobotModule& m : inchworm_.modules) {
    const int j = mj_name2id(model.get(), mjOBJ_JOINT, m.name.c_str());
    ASSERT_GE(j, 0) << m.name;
    EXPECT_EQ(model->jnt_type[j], mjJNT_HINGE);
    EXPECT_TRUE(model->jnt_limited[j]);
    EXPECT_NEAR(model->jnt_range[2 * j], -std::numbers::pi / 2, 1e-9);
    EXPECT_NEAR(model->jnt_range[2 * j + 1], std::numbers::pi / 2, 1e-9);
    EXPECT_DOUBLE_EQ(model->dof_armature[model->jnt_dofadr[j]], 0.001);
    const int a = mj_name2id(model.get(), mjOBJ_ACTUATOR, m.name.c_str());
    ASSERT_GE(a, 0);
    EXPECT_EQ(model->actuator_trnid[2 * a], j);
    EXPECT_FALSE(model->actuator_ctrllimited[a]);
  }
  for (int g = 0; g < model->ngeom; ++g) {
    if (model->geom_contype[g] == 0 && model->geom_conaffinity[g] == 0) continue;  // drawn only
    EXPECT_DOUBLE_EQ(model->geom_solref[2 * g], 0.004);
    EXPECT_DOUBLE_EQ(model->geom_friction[3 * g], 0.6);
  }
}

// The look (robot_look.hpp) is drawn only: every drawn geom is out of every contact and
// the colliding geoms are the six module boxes and the floor, as before the look; the
// drawn body of a module sits 1 mm inside its box, so two joined modules never draw a
// face in the same plane (no z-fighting); each module carries its label site.
TEST_F(RobotMjcf, TheLookNeitherCollidesNorOverlapsAndLabelsEveryModule) {
  for (const RobotDescription* robot : {&inchworm_, &dog_}) {
    ModelPtr model(load_mjcf_model(robot_mjcf(*robot, module_)));
    int colliding = 0, drawn = 0;
    for (int g = 0; g < model->ngeom; ++g) {
      const bool collides = model->geom_contype[g] != 0 || model->geom_conaffinity[g] != 0;
      colliding += collides ? 1 : 0;
      if (model->geom_group[g] == 1) {
        ++drawn;
        EXPECT_FALSE(collides) << robot->name << " geom " << g;
      }
      if (collides && model->geom_bodyid[g] != 0) {
        EXPECT_EQ(model->geom_group[g], 3) << "collision boxes are not drawn";
      }
    }
    EXPECT_EQ(colliding, 7) << robot->name;
    EXPECT_GT(drawn, 6 * 12) << robot->name << ": body, 10 connectors, plate or cap per module";
    const double w = robot->geometry.width_m;
    const double h = robot->geometry.height_m;
    for (const RobotModule& m : robot->modules) {
      const int box = mj_name2id(model.get(), mjOBJ_GEOM, (m.name + "_box").c_str());
      ASSERT_GE(box, 0);
      const int body = model->geom_bodyid[box];
      int shells = 0;
      for (int g = 0; g < model->ngeom; ++g) {
        if (g == box || model->geom_bodyid[g] != body || model->geom_type[g] != mjGEOM_BOX || model->geom_group[g] != 1)
          continue;
        if (model->geom_size[3 * g + 2] < 0.01) continue;  // a mark, not the body
        ++shells;
        EXPECT_NEAR(model->geom_size[3 * g], w / 2 - 0.001, 1e-9);
        EXPECT_NEAR(model->geom_size[3 * g + 1], w / 2 - 0.001, 1e-9);
        EXPECT_NEAR(model->geom_size[3 * g + 2], h / 2 - 0.001, 1e-9);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(model->geom_pos[3 * g + k], model->geom_pos[3 * box + k], 1e-12);
      }
      EXPECT_EQ(shells, 1) << m.name;
      const std::string label = fmt::format("label:{} 0x{:02x}", m.name, m.i2c_address);
      EXPECT_GE(mj_name2id(model.get(), mjOBJ_SITE, label.c_str()), 0) << label;
    }
  }
}

TEST_F(RobotMjcf, ModuleCentreOfGravityIs70mmUp) {
  const std::string one = R"(
[robot]
name = "one"
root = "a"
root_length_along = "+z"
root_hinge_along = "+x"
[[module]]
name = "a"
i2c_address = 0x20
joint_axis = "+x"
)";
  const RobotDescription robot = parse_robot_description(one, "one.toml");
  MjcfOptions options;
  options.drop_height_m = 0.0;
  RobotWorld world(robot, module_, options);
  EXPECT_NEAR(world.robot_mass_kg(), 0.180, 1e-12);
  const Eigen::Vector3d com = world.centre_of_mass_m() - world.base_position_m();
  EXPECT_NEAR(com.z(), 0.070, 1e-12);  // handout 3.2.1
  EXPECT_NEAR(com.x(), 0.0, 1e-12);
  EXPECT_NEAR(com.y(), 0.0, 1e-12);
  EXPECT_NEAR(world.base_position_m().z(), 0.0, 1e-12);  // standing on its base face
}

TEST_F(RobotMjcf, PayloadIsAnEightVertexConvexMesh) {
  MjcfOptions options;
  options.payload = PayloadOptions{};
  options.payload->mass_kg = 0.35;
  ModelPtr model(load_mjcf_model(robot_mjcf(inchworm_, module_, options)));
  const int g = mj_name2id(model.get(), mjOBJ_GEOM, "payload");
  ASSERT_GE(g, 0);
  EXPECT_EQ(model->geom_type[g], mjGEOM_MESH);
  ASSERT_EQ(model->nmesh, 1);
  EXPECT_EQ(model->mesh_vertnum[0], 8);
  const int b = mj_name2id(model.get(), mjOBJ_BODY, "payload");
  EXPECT_DOUBLE_EQ(model->body_mass[b], 0.35);
  EXPECT_EQ(model->geom_priority[g], 1);
}

TEST_F(RobotMjcf, RejectsBadOptions) {
  MjcfOptions o;
  o.steps_per_tick = 0;
  EXPECT_THROW(robot_mjcf(inchworm_, module_, o), RangeError);
  o = {};
  o.contact_time_constant_s = 0.001;  // < 2 dt
  EXPECT_THROW(robot_mjcf(inchworm_, module_, o), RangeError);
  o = {};
  o.payload = PayloadOptions{};
  o.payload->mass_kg = 0.0;
  EXPECT_THROW(robot_mjcf(inchworm_, module_, o), RangeError);
}

TEST_F(RobotMjcf, BrokenMjcfReportsMuJoCosMessage) {
  try {
    ModelPtr model(load_mjcf_model("<mujoco><worldbody><geom type=\"nonsense\"/></worldbody></mujoco>"));
    FAIL() << "loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo cannot load the MJCF"), std::string::npos) << e.what();
  }
}

TEST_F(RobotMjcf, ReflectedMotorInertia) {
  // (2.7e-7 + 0.4e-7) kg m^2 * 192^2 (data/module.toml)
  EXPECT_NEAR(reflected_motor_inertia_kg_m2(module_), 3.1e-7 * 192 * 192, 1e-12);
}

}  // namespace
}  // namespace dofbox

#include "dofbox/sim_robot/robot_mjcf.hpp"
#include "dofbox/sim_robot/robot_look.hpp"

#include <algorithm>
#include <limits>
#include <set>

#include <Eigen/Geometry>
#include <fmt/format.h>

namespace dofbox {
namespace {

std::string num(double v) {
  if (std::abs(v) < 1e-15) v = 0.0;
  return fmt::format("{:.12g}", v);
}

std::string vec(const Eigen::Vector3d& v) {
  return fmt::format("{} {} {}", num(v.x()), num(v.y()), num(v.z()));
}

std::string quat(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return fmt::format("{} {} {} {}", num(q.w()), num(q.x()), num(q.y()), num(q.z()));
}

void check(bool ok, const std::string& what) {
  if (!ok) throw RangeError("robot_mjcf: " + what);
}

struct Builder {
  const RobotDescription& robot;
  const ModuleParameters& module;
  const MjcfOptions& options;
  Eigen::Vector3d lift{Eigen::Vector3d::Zero()};
  std::set<std::pair<std::size_t, ModulePart>> visited;
  std::string out;
  int connector_count = 0;

  Eigen::Isometry3d world_from(std::size_t m) const {
    Eigen::Isometry3d t = robot.world_from_module[m];
    t.translation() += lift;
    return t;
  }

  std::string part_name(std::size_t m, ModulePart part) const {
    return robot.modules[m].name + (part == ModulePart::main ? "_main" : "_output");
  }

  void inertial(const std::string& indent, ModulePart part) {
    const double w = robot.geometry.width_m;
    const double h = robot.geometry.height_m;
    const double hinge = robot.geometry.hinge_height_m;
    const double m_total = module.mechanics.mass_kg;
    const double m_out = options.output_part_mass_kg;
    const double m_main = m_total - m_out;
    if (part == ModulePart::main) {
      // Combined centre of gravity at (0, 0, cg) in the zero pose (handout 3.2.1).
      const double cg = module.mechanics.centre_of_gravity_height_m;
      const Eigen::Vector3d c((-m_out * w / 2) / m_main, 0.0, (m_total * cg - m_out * hinge) / m_main);
      const Eigen::Vector3d i(m_main * (w * w + h * h) / 12, m_main * (w * w + h * h) / 12,
                              m_main * (2 * w * w) / 12);
      out += fmt::format("{}<inertial pos=\"{}\" mass=\"{}\" diaginertia=\"{}\"/>\n", indent, vec(c),
                         num(m_main), vec(i));
    } else {
      const Eigen::Vector3d c(w / 2, 0.0, hinge);
      const Eigen::Vector3d i(m_out * (2 * w * w) / 12, m_out * w * w / 12, m_out * w * w / 12);
      out += fmt::format("{}<inertial pos=\"{}\" mass=\"{}\" diaginertia=\"{}\"/>\n", indent, vec(c),
                         num(m_out), vec(i));
    }
  }

  void body(std::size_t m, ModulePart part, const Eigen::Isometry3d& world_from_parent,
            bool hinge_into, int depth) {
    visited.insert({m, part});
    const std::string indent(static_cast<std::size_t>(2 * depth + 4), ' ');
    const std::string inner = indent + "  ";
    const Eigen::Isometry3d world_from_this = world_from(m);
    const Eigen::Isometry3d rel = world_from_parent.inverse() * world_from_this;
    out += fmt::format("{}<body name=\"{}\" pos=\"{}\" quat=\"{}\">\n", indent, part_name(m, part),
                       vec(rel.translation()), quat(rel.linear()));
    if (depth == 0) out += inner + "<freejoint name=\"root\"/>\n";
    if (hinge_into) {
      // Joint angle = output relative to main about joint_sign * x: a main part that is
      // the child turns the other way.
      const double sign = robot.modules[m].joint_sign * (part == ModulePart::output ? 1.0 : -1.0);
      const double range = module.mechanics.range_rad;
      out += fmt::format(
          "{}<joint name=\"{}\" type=\"hinge\" pos=\"0 0 {}\" axis=\"{} 0 0\" limited=\"true\" "
          "range=\"{} {}\" armature=\"{}\" damping=\"{}\"/>\n",
          inner, robot.modules[m].name, num(robot.geometry.hinge_height_m), num(sign), num(-range),
          num(range), num(options.armature_kg_m2), num(options.joint_damping_Nm_s_per_rad));
    }
    inertial(inner, part);
    if (part == ModulePart::main) {
      const double w = robot.geometry.width_m;
      const double h = robot.geometry.height_m;
      out += fmt::format(
          "{}<geom name=\"{}_box\" class=\"robot\" type=\"box\" size=\"{} {} {}\" pos=\"0 0 {}\" material=\"{}\" group=\"3\"/>\n",
          inner, robot.modules[m].name, num(w / 2), num(w / 2), num(h / 2), num(h / 2), module_material_name(m));
    }
    // What is drawn (robot_look.hpp): visual-only geoms, no contact, no mass.
    out += mjcf_module_visuals(robot, m, part, inner);
    for (const RobotConnection& c : robot.connections) {
      if (c.module_a == m && find_connector(robot.geometry, c.connector_a)->part == part) {
        out += mjcf_connection_visual(robot, c, inner);
      }
    }
    // Children: the module's other part through the hinge, then connected parts.
    const ModulePart other = part == ModulePart::main ? ModulePart::output : ModulePart::main;
    if (!visited.count({m, other})) body(m, other, world_from_this, true, depth + 1);
    for (const RobotConnection& c : robot.connections) {
      for (int end = 0; end < 2; ++end) {
        const std::size_t here_m = end == 0 ? c.module_a : c.module_b;
        const std::string& here_c = end == 0 ? c.connector_a : c.connector_b;
        const std::size_t there_m = end == 0 ? c.module_b : c.module_a;
        const std::string& there_c = end == 0 ? c.connector_b : c.connector_a;
        if (here_m != m || find_connector(robot.geometry, here_c)->part != part) continue;
        const ModulePart there_part = find_connector(robot.geometry, there_c)->part;
        if (visited.count({there_m, there_part})) continue;
        if (options.connector_masses) {
          const Eigen::Vector3d p = find_connector(robot.geometry, here_c)->position_m;
          const double mc = module.mechanics.male_connector_mass_kg;
          const double i = mc * 0.005 * 0.005 / 6;  // ~1 cm tube, inertia negligible
          out += fmt::format(
              "{}<body name=\"connector{}\" pos=\"{}\"><inertial pos=\"0 0 0\" mass=\"{}\" "
              "diaginertia=\"{} {} {}\"/></body>\n",
              inner, connector_count++, vec(p), num(mc), num(i), num(i), num(i));
        }
        body(there_m, there_part, world_from_this, false, depth + 1);
      }
    }
    out += indent + "</body>\n";
  }
};

}  // namespace

double reflected_motor_inertia_kg_m2(const ModuleParameters& module) {
  const double r = module.reducer.ratio;
  return (module.motor.rotor_inertia_kg_m2 + module.reducer.inertia_at_motor_kg_m2) * r * r;
}

double mjcf_timestep_s(const ModuleParameters& module, const MjcfOptions& options) {
  return 1.0 / (module.controller.tick_rate_Hz * options.steps_per_tick);
}

double robot_mass_kg(const RobotDescription& robot, const ModuleParameters& module,
                     const MjcfOptions& options) {
  double mass = static_cast<double>(robot.modules.size()) * module.mechanics.mass_kg;
  if (options.connector_masses) {
    mass += static_cast<double>(robot.connections.size()) * module.mechanics.male_connector_mass_kg;
  }
  return mass;
}

std::string robot_mjcf(const RobotDescription& robot, const ModuleParameters& module,
                       const MjcfOptions& options) {
  check(options.steps_per_tick >= 1, fmt::format("steps_per_tick = {} must be >= 1", options.steps_per_tick));
  const double dt = mjcf_timestep_s(module, options);
  check(options.contact_time_constant_s >= 2 * dt,
        fmt::format("contact_time_constant_s = {} must be >= 2 timesteps = {}",
                    options.contact_time_constant_s, 2 * dt));
  check(options.contact_damping_ratio > 0, "contact_damping_ratio must be > 0");
  check(options.floor_friction >= 0, "floor_friction must be >= 0");
  check(options.impratio >= 1, fmt::format("impratio = {} must be >= 1", options.impratio));
  check(options.noslip_iterations >= 0,
        fmt::format("noslip_iterations = {} must be >= 0", options.noslip_iterations));
  check(options.armature_kg_m2 >= 0, "armature_kg_m2 must be >= 0");
  check(options.joint_damping_Nm_s_per_rad >= 0, "joint_damping_Nm_s_per_rad must be >= 0");
  check(options.output_part_mass_kg > 0 && options.output_part_mass_kg < module.mechanics.mass_kg,
        fmt::format("output_part_mass_kg = {} must be in (0, module mass {})",
                    options.output_part_mass_kg, module.mechanics.mass_kg));
  if (options.payload) {
    const PayloadOptions& p = *options.payload;
    check(p.mass_kg > 0, fmt::format("payload mass_kg = {} must be > 0", p.mass_kg));
    check(p.size_m.minCoeff() > 0, "payload size_m must be > 0");
    check(p.friction >= 0, "payload friction must be >= 0");
  }

  Builder b{robot, module, options, Eigen::Vector3d::Zero(), {}, {}, 0};
  double min_z = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < robot.modules.size(); ++i) {
    for (const Eigen::Vector3d& c : robot.box_corners_world_m(i)) min_z = std::min(min_z, c.z());
  }
  b.lift = Eigen::Vector3d(0, 0, options.drop_height_m - min_z);

  std::string& out = b.out;
  const std::string solref = fmt::format("{} {}", num(options.contact_time_constant_s),
                                         num(options.contact_damping_ratio));
  out += fmt::format("<mujoco model=\"{}\">\n", robot.name);
  out += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  // Full precision: the 264 Hz tick must land on a step boundary.
  out += fmt::format(
      "  <option timestep=\"{:.17g}\" gravity=\"0 0 -9.81\" cone=\"{}\" impratio=\"{}\" "
      "noslip_iterations=\"{}\"/>\n",
      dt, options.elliptic_cone ? "elliptic" : "pyramidal", num(options.impratio), options.noslip_iterations);
  // Frictionless (friction 0): normal force only, condim 1.
  const int floor_condim = options.floor_friction > 0 ? 3 : 1;
  out += "  <size njmax=\"1000\" nconmax=\"300\"/>\n";
  out += mjcf_look_sections();  // visual only (robot_look.hpp)
  out += "  <default>\n";
  out += fmt::format(
      "    <default class=\"robot\"><geom contype=\"1\" conaffinity=\"2\" condim=\"{}\" "
      "friction=\"{} 0.005 0.0001\" solref=\"{}\"/></default>\n",
      floor_condim, num(options.floor_friction), solref);
  out += mjcf_look_default();
  out += "  </default>\n";
  if (options.payload) {
    const Eigen::Vector3d h = options.payload->size_m / 2;
    std::string vertices;
    for (int k = 0; k < 8; ++k) {
      if (k) vertices += "  ";
      vertices += vec(Eigen::Vector3d((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(),
                                      (k & 4) ? h.z() : -h.z()));
    }
    out += "  <asset>\n";
    out += fmt::format("    <mesh name=\"payload_mesh\" vertex=\"{}\"/>\n", vertices);
    out += "  </asset>\n";
  }
  out += "  <worldbody>\n";
  out += mjcf_look_lights();
  out += fmt::format(
      "    <geom name=\"floor\" type=\"plane\" size=\"10 10 0.1\" material=\"dofbox_floor\" contype=\"2\" conaffinity=\"3\" "
      "condim=\"{}\" friction=\"{} 0.005 0.0001\" solref=\"{}\"/>\n",
      floor_condim, num(options.floor_friction), solref);
  b.body(robot.root, ModulePart::main, Eigen::Isometry3d::Identity(), false, 0);
  if (options.payload) {
    const PayloadOptions& p = *options.payload;
    const Eigen::Vector3d s = p.size_m;
    const Eigen::Vector3d i(p.mass_kg * (s.y() * s.y() + s.z() * s.z()) / 12,
                            p.mass_kg * (s.x() * s.x() + s.z() * s.z()) / 12,
                            p.mass_kg * (s.x() * s.x() + s.y() * s.y()) / 12);
    out += fmt::format("    <body name=\"payload\" pos=\"{} {} {}\">\n", num(p.centre_xy_m.x()),
                       num(p.centre_xy_m.y()), num(s.z() / 2 + options.drop_height_m));
    out += "      <freejoint name=\"payload\"/>\n";
    out += fmt::format("      <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{}\"/>\n",
                       num(p.mass_kg), vec(i));
    // Two geoms of the same box. Against the robot an 8-vertex convex mesh (facts.md:
    // box-box contact gave phantom deep contacts): contype 0 / conaffinity 1, the robot
    // only. On the floor a primitive box (contype 0 / conaffinity 2, the floor only):
    // MuJoCo 2.2.2 gives a mesh on a plane only 3 contacts, and under a push the tilting
    // moment F h moves the weight onto them so unevenly that one reaches its own cone
    // and the box creeps (4.1 mm in 10 s at 0.95 mu m g, impratio and noslip do not
    // help); box-plane gives the 4 corners and the box sticks (0.007 mm in 10 s at
    // 0.95 mu m g, tests/test_contact_coulomb.cpp). Group 3: not drawn twice.
    const int condim = p.friction > 0 ? 3 : 1;
    out += fmt::format(
        "      <geom name=\"payload\" type=\"mesh\" mesh=\"payload_mesh\" contype=\"0\" "
        "conaffinity=\"1\" condim=\"{}\" priority=\"1\" friction=\"{} 0.005 0.0001\" solref=\"{}\"/>\n",
        condim, num(p.friction), solref);
    out += fmt::format(
        "      <geom name=\"payload_floor\" type=\"box\" size=\"{}\" group=\"3\" contype=\"0\" "
        "conaffinity=\"2\" condim=\"{}\" priority=\"1\" friction=\"{} 0.005 0.0001\" solref=\"{}\"/>\n",
        vec(s / 2), condim, num(p.friction), solref);
    out += "    </body>\n";
  }
  out += "  </worldbody>\n";
  out += "  <actuator>\n";
  for (const RobotModule& m : robot.modules) {
    out += fmt::format("    <motor name=\"{}\" joint=\"{}\" gear=\"1\" ctrllimited=\"false\"/>\n",
                       m.name, m.name);
  }
  out += "  </actuator>\n";
  out += "</mujoco>\n";
  return out;
}

}  // namespace dofbox

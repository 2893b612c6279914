#include "dofbox/sim_robot/robot_look.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <fmt/format.h>

namespace dofbox {
namespace {

constexpr double kInset_m = 0.001;              // body drawn this much inside the box
constexpr double kConnectorRadius_m = 0.008;
constexpr double kPlateRadius_m = 0.019;        // output plate
constexpr double kCapRadius_m = 0.012;          // axle cap on the -x face
constexpr double kMaleConnectorRadius_m = 0.0055;

std::string num(double v) {
  if (std::abs(v) < 1e-12) v = 0.0;
  return fmt::format("{:.6g}", v);
}

std::string vec(const Eigen::Vector3d& v) { return fmt::format("{} {} {}", num(v.x()), num(v.y()), num(v.z())); }

// A cylinder from `a` to `b` (module frame).
std::string cylinder(const std::string& indent, const std::string& material, double radius_m,
                     const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return fmt::format("{}<geom class=\"look\" type=\"cylinder\" size=\"{}\" fromto=\"{} {}\" material=\"{}\"/>\n",
                     indent, num(radius_m), vec(a), vec(b), material);
}

// matplotlib's tab10, the first six (matplotlib/_color_data.py TABLEAU_COLORS).
constexpr std::array<std::array<int, 3>, 6> kTab10{{
    {0x1f, 0x77, 0xb4},  // tab:blue
    {0xff, 0x7f, 0x0e},  // tab:orange
    {0x2c, 0xa0, 0x2c},  // tab:green
    {0xd6, 0x27, 0x28},  // tab:red
    {0x94, 0x67, 0xbd},  // tab:purple
    {0x8c, 0x56, 0x4b},  // tab:brown
}};

}  // namespace

std::array<double, 3> module_colour_rgb(std::size_t module_index) {
  const auto& c = kTab10[module_index % kTab10.size()];
  return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
}

std::string module_material_name(std::size_t module_index) {
  return fmt::format("dofbox_module{}", module_index % kTab10.size());
}

std::array<double, 3> joint_colour_rgb() { return {0.98, 0.80, 0.08}; }

std::string mjcf_look_default() {
  return "    <default class=\"look\"><geom contype=\"0\" conaffinity=\"0\" group=\"1\" density=\"0\"/></default>\n";
}

std::string mjcf_module_visuals(const RobotDescription& robot, std::size_t module, ModulePart part,
                                const std::string& indent) {
  const ModuleGeometry& g = robot.geometry;
  const double r = g.width_m / 2;
  std::string out;
  if (part == ModulePart::main) {
    out += fmt::format("{}<geom class=\"look\" type=\"box\" size=\"{} {} {}\" pos=\"0 0 {}\" material=\"{}\"/>\n",
                       indent, num(r - kInset_m), num(r - kInset_m), num(g.height_m / 2 - kInset_m),
                       num(g.height_m / 2), module_material_name(module));
    // The axle's cap on the -x face, under that face's connector.
    out += cylinder(indent, "dofbox_joint", kCapRadius_m, Eigen::Vector3d(-r + kInset_m + 0.0005, 0, g.hinge_height_m),
                    Eigen::Vector3d(-r + 0.0006, 0, g.hinge_height_m));
    out += fmt::format("{}<site name=\"{}{} 0x{:02x}\" group=\"5\" pos=\"0 0 {}\" size=\"0.001\"/>\n", indent,
                       kLabelSitePrefix, robot.modules[module].name, robot.modules[module].i2c_address,
                       num(g.height_m / 2));
  } else {
    // The output plate and its index mark (along the output part's +z), proud of the face.
    out += cylinder(indent, "dofbox_joint", kPlateRadius_m, Eigen::Vector3d(r - kInset_m - 0.0005, 0, g.hinge_height_m),
                    Eigen::Vector3d(r - 0.0006, 0, g.hinge_height_m));
    out += fmt::format("{}<geom class=\"look\" type=\"box\" size=\"0.0002 0.0016 {}\" pos=\"{} 0 {}\" material=\"dofbox_mark\"/>\n",
                       indent, num((kPlateRadius_m - kConnectorRadius_m) / 2 - 0.0005), num(r - 0.0005),
                       num(g.hinge_height_m + (kPlateRadius_m + kConnectorRadius_m) / 2));
  }
  for (const ConnectorSpec& c : module_connectors(g)) {
    if (c.part != part) continue;
    // From inside the drawn body to 0.3 mm short of the face: two joined connectors keep
    // a gap, so they never share a plane either.
    out += cylinder(indent, "dofbox_connector", kConnectorRadius_m, c.position_m - c.normal * (kInset_m + 0.0005),
                    c.position_m - c.normal * 0.0003);
  }
  return out;
}

std::string mjcf_connection_visual(const RobotDescription& robot, const RobotConnection& connection,
                                   const std::string& indent) {
  const ConnectorSpec c = *find_connector(robot.geometry, connection.connector_a);
  return cylinder(indent, "dofbox_male_connector", kMaleConnectorRadius_m, c.position_m - c.normal * 0.002,
                  c.position_m + c.normal * 0.002);
}

std::string mjcf_look_sections() {
  std::string out;
  out += "  <visual>\n";
  out += "    <global offwidth=\"1920\" offheight=\"1080\"/>\n";
  out += "    <quality shadowsize=\"4096\" numslices=\"20\" numstacks=\"2\" numquads=\"1\"/>\n";
  out += "    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.35 0.35 0.35\" specular=\"0.05 0.05 0.05\"/>\n";
  out += "  </visual>\n";
  out += "  <asset>\n";
  out += "    <texture name=\"dofbox_sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.93 0.95 0.97\" "
         "rgb2=\"0.62 0.70 0.78\" width=\"64\" height=\"64\"/>\n";
  out += "    <texture name=\"dofbox_grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.92 0.92 0.90\" "
         "rgb2=\"0.84 0.84 0.82\" width=\"256\" height=\"256\" mark=\"edge\" markrgb=\"0.55 0.55 0.55\"/>\n";
  out += fmt::format("    <material name=\"{}\" texture=\"dofbox_grid\" texrepeat=\"10 10\" texuniform=\"true\"/>\n",
                     kFloorMaterial);
  for (std::size_t i = 0; i < kTab10.size(); ++i) {
    const auto c = module_colour_rgb(i);
    out += fmt::format("    <material name=\"{}\" rgba=\"{:.3f} {:.3f} {:.3f} 1\" specular=\"0.3\" shininess=\"0.4\"/>\n",
                       module_material_name(i), c[0], c[1], c[2]);
  }
  const auto j = joint_colour_rgb();
  out += fmt::format("    <material name=\"dofbox_joint\" rgba=\"{:.3f} {:.3f} {:.3f} 1\" specular=\"0.4\" shininess=\"0.6\"/>\n",
                     j[0], j[1], j[2]);
  out += "    <material name=\"dofbox_mark\" rgba=\"0.08 0.08 0.08 1\"/>\n";
  out += "    <material name=\"dofbox_connector\" rgba=\"0.22 0.22 0.24 1\" specular=\"0.2\"/>\n";
  out += "    <material name=\"dofbox_male_connector\" rgba=\"0.78 0.79 0.81 1\" specular=\"0.8\" shininess=\"0.8\"/>\n";
  out += "  </asset>\n";
  return out;
}

std::string mjcf_look_lights() {
  // Two suns 9 degrees apart, half the light each: where one of them is blocked the floor
  // is in half shadow, a penumbra that softens the contact shadow's edge.
  return "    <light name=\"dofbox_sun\" directional=\"true\" pos=\"0 0 4\" dir=\"0.3 0.5 -1\" "
         "diffuse=\"0.3 0.3 0.3\" specular=\"0.1 0.1 0.1\" castshadow=\"true\"/>\n"
         "    <light name=\"dofbox_sun2\" directional=\"true\" pos=\"0 0 4\" dir=\"0.45 0.4 -1\" "
         "diffuse=\"0.3 0.3 0.3\" specular=\"0.1 0.1 0.1\" castshadow=\"true\"/>\n";
}

}  // namespace dofbox

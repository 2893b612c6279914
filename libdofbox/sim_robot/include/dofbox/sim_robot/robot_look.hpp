#pragma once
// How the generated MJCF looks when rendered (robot_renderer.hpp, MuJoCo's simulate):
// the visual elements only. Nothing here changes the physics: textures, materials and
// lights are not bodies, and a geom's material or colour does not enter any contact.
//
//   * module i has material dofbox_module<i mod 6>, whose colour is matplotlib's
//     "tab10" colour i mod 6 (tab:blue, tab:orange, tab:green, tab:red, tab:purple,
//     tab:brown), the colour of module i + 1 in the plots (scripts/plot_ex07.py, ...).
//   * the floor has material dofbox_floor: a light grey checker of 10 cm squares with a
//     line every 20 cm, so distances can be read off a picture.
//   * a gradient sky, a soft headlight, two directional lights from above 9 degrees
//     apart that cast shadows (a soft edge where only one is blocked; 4096-texel shadow
//     maps that the renderer spreads over 1.6 m: no jagged edges at 1280 x 720), and an
//     offscreen buffer up to 1920 x 1080 (the renderer sets its own).
//
// What a module looks like (mjcf_module_visuals): visual-only geoms (contype 0,
// conaffinity 0, group 1, density 0; the model takes its inertia from explicit
// <inertial> elements, so they change neither contacts nor masses). The collision box
// itself is in group 3, which MuJoCo does not draw.
//   * the body: the module's box, 1 mm smaller on every side, so two modules joined
//     face to face (or within the 0.5 mm the robot files allow) never draw two faces in
//     one plane (no z-fighting) and show the seam where they meet;
//   * every female connector: a dark grey disc (8 mm radius) on its face;
//   * the joint: the output plate on the hinge axis (a 19 mm disc on the +x face of the
//     top square, in the joint colour, with a dark index mark that turns with the
//     output part) and the axle's cap on the -x face (12 mm, joint colour);
//   * every connection: the double male connector, an aluminium tube through both faces;
//   * a label site `label:<name> 0x<i2c address>` (group 5, not drawn as a site) at the
//     centre of the box: RobotRenderer writes that text there when module labels are on.
#include <array>
#include <cstddef>
#include <string>

#include "dofbox/robot/robot_description.hpp"

namespace dofbox {

/// RGB (0..1) of module i (0-based): matplotlib's tab10 colour i mod 6.
std::array<double, 3> module_colour_rgb(std::size_t module_index);

/// MJCF `name` of module i's material ("dofbox_module<i mod 6>").
std::string module_material_name(std::size_t module_index);
inline constexpr const char* kFloorMaterial = "dofbox_floor";

/// RGB (0..1) of the joint (output plate, axle cap): a yellow no module colour is near,
/// lighter than any module in grey scale.
std::array<double, 3> joint_colour_rgb();

/// Prefix of the label sites' names; the rest of the name is the label's text.
inline constexpr const char* kLabelSitePrefix = "label:";

/// The `<default class="look">` element (visual-only geoms), for inside <default>.
std::string mjcf_look_default();
/// Visual geoms of module `module`'s `part`, for inside that part's <body> (whose frame
/// is the module frame M in the zero pose), each line starting with `indent`.
std::string mjcf_module_visuals(const RobotDescription& robot, std::size_t module, ModulePart part,
                                const std::string& indent);
/// The double male connector of `connection`, for inside the body of module_a's part
/// that carries connector_a.
std::string mjcf_connection_visual(const RobotDescription& robot, const RobotConnection& connection,
                                   const std::string& indent);

/// `<visual>` and `<asset>` sections (textures, materials), for directly under <mujoco>.
std::string mjcf_look_sections();
/// The lights, for directly inside <worldbody>.
std::string mjcf_look_lights();

}  // namespace dofbox

#pragma once
// Pictures of the simulated robot: MuJoCo 2.2.2's own renderer (mjr_*) on a headless
// OpenGL context from EGL. Mesa's surfaceless platform (llvmpipe, no GPU, no display)
// is asked for first, then the default display (shared/notes/facts.md: the default
// display alone fails on a machine without one).
//
// The renderer works on its own copy of the model, so the physics never sees it: the
// offscreen buffer size and multisampling are set on the copy, and a frame is posed
// from the joint positions (qpos) alone (mj_kinematics), whatever world produced them.
//
// Threads: an OpenGL context is current on one thread. A RobotRenderer must be
// created, used and destroyed on the same thread.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dofbox/base/errors.hpp"

struct mjModel_;
struct mjData_;

namespace dofbox {

/// No OpenGL context could be had (no EGL library or device, no display), or no
/// encoder: a picture or video cannot be made. what() says why, in one line.
class RenderUnavailable : public Error {
 public:
  using Error::Error;
};

/// Whether a headless OpenGL context can be made here: empty when it can, else the
/// reason in one line (no EGL display, no config, ...). Cheap after the first call.
std::string headless_gl_problem();

/// An RGB image, 8 bits per channel, rows top to bottom.
struct RgbImage {
  int width{};
  int height{};
  std::vector<std::uint8_t> rgb;  // width * height * 3
};

/// Writes `image` as a PNG (libpng). Throws Error naming the path.
void write_png(const std::filesystem::path& path, const RgbImage& image);
/// Reads a PNG written by write_png (8-bit RGB or RGBA; alpha dropped). Throws Error.
RgbImage read_png(const std::filesystem::path& path);

/// A free camera looking at `lookat_m` from `distance_m` away; azimuth about world z
/// (0: looking along +x, 90: along +y), elevation negative looking down [deg].
struct CameraView {
  Eigen::Vector3d lookat_m{Eigen::Vector3d::Zero()};
  double distance_m{1.0};
  double azimuth_deg{120.0};
  double elevation_deg{-25.0};
  /// Where the scale bar (RenderOptions::scale_bar) starts on the floor: set by
  /// framed_camera; when empty, placed in front of the robot's present pose.
  std::optional<Eigen::Vector3d> scale_bar_start_m;
};

/// The named views of the photos: iso (from the front-right, above), side (from -y,
/// x to the right), top (from above, x to the right).
enum class PhotoView { iso, side, top };
const char* photo_view_name(PhotoView view);

struct RenderOptions {
  int width{960};
  int height{540};
  int multisamples{0};     // MSAA samples (MuJoCo's offsamples); 0: none; photos use 4
  bool shadows{false};     // shadow map pass (costly on llvmpipe)
  /// Each module's name and bus address ("m1 0x10") on a dark label at its box (the
  /// model's label sites, robot_look.hpp).
  bool module_labels{false};
  /// A 100 mm scale bar (ten 10 mm blocks, black and white) on the floor in front of
  /// the robot, with its length written beside it.
  bool scale_bar{false};
};

class RobotRenderer {
 public:
  /// Makes the OpenGL context and uploads a copy of `model`. Throws RenderUnavailable
  /// (one line: what failed) when there is no OpenGL context, Error otherwise.
  RobotRenderer(const mjModel_& model, const RenderOptions& options);
  ~RobotRenderer();
  RobotRenderer(const RobotRenderer&) = delete;
  RobotRenderer& operator=(const RobotRenderer&) = delete;

  const RenderOptions& options() const { return options_; }
  /// The GL renderer string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  const std::string& gl_renderer() const { return gl_renderer_; }

  /// Poses the model copy with `qpos` (model.nq values; mj_kinematics + mj_camlight).
  void pose(const double* qpos);
  /// Centre of mass of the robot (the root's subtree) in the present pose [m].
  Eigen::Vector3d robot_centre_of_mass_m() const;
  /// The camera of a named view of the robot in the present pose, aimed at the centre of
  /// the robot's bounding box (its geoms' corners, the scale bar's when it is drawn) as
  /// seen from that view, at the distance where the box fills `fill` of the frame's
  /// width or height, whichever it reaches first (perspective included).
  CameraView photo_camera(PhotoView view, double fill = 0.85) const;
  /// The same for any direction (azimuth, elevation of `direction`; its lookat and
  /// distance are replaced).
  CameraView framed_camera(CameraView direction, double fill = 0.85) const;
  /// The same, framing `points` (e.g. the robot_points_m of several poses).
  CameraView framed_camera(CameraView direction, double fill, const std::vector<Eigen::Vector3d>& points) const;
  /// Corners of the boxes around the robot's geoms in the present pose [m].
  std::vector<Eigen::Vector3d> robot_points_m() const;

  /// Renders the present pose from `camera`, with `overlay_left` / `overlay_right`
  /// (lines separated by '\n', drawn top-left as two columns: keys light grey, values
  /// white, on a dark translucent panel) when not empty.
  RgbImage render(const CameraView& camera, const std::string& overlay_left = {},
                  const std::string& overlay_right = {});
  /// The same into `image`, reusing its storage (a video renders every frame into one).
  void render_into(RgbImage& image, const CameraView& camera, const std::string& overlay_left = {},
                   const std::string& overlay_right = {});

 private:
  struct Gl;
  Eigen::Vector3d scale_bar_start_m(const CameraView& camera, const std::vector<Eigen::Vector3d>& points) const;
  void add_scale_bar(const CameraView& camera);
  void draw_labels(const CameraView& camera);
  void draw_overlay(const std::string& left, const std::string& right);
  RenderOptions options_;
  std::unique_ptr<Gl> gl_;
  mjModel_* model_{nullptr};
  mjData_* data_{nullptr};
  int root_body_{0};
  std::string gl_renderer_;
};

/// Photo of a robot in its zero pose: generates the world for `mjcf`, renders `view`
/// at width x height with shadows, 4x multisampling, module labels and the scale bar,
/// framed by photo_camera(view). Throws RenderUnavailable.
RgbImage photograph_mjcf(const std::string& mjcf, PhotoView view, int width = 1280, int height = 720);

/// Mean and standard deviation of an image's luminance (0..255), and the fraction of
/// pixels that differ from the top-left pixel by more than 16 in any channel: what the
/// tests call "not blank".
struct ImageStatistics {
  double mean{};
  double sd{};
  double fraction_unlike_corner{};
};
ImageStatistics image_statistics(const RgbImage& image);

}  // namespace dofbox

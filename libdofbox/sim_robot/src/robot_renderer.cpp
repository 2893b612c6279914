#include "dofbox/sim_robot/robot_renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/sim_robot/robot_look.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

namespace dofbox {

// ---------------------------------------------------------------------------- PNG

void write_png(const std::filesystem::path& path, const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3) {
    throw Error(fmt::format("write_png {}: image {} x {} with {} bytes", path.string(), image.width, image.height,
                            image.rgb.size()));
  }
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wbe");
  if (f == nullptr) throw Error(fmt::format("write_png: cannot open {}: {}", tmp.string(), std::strerror(errno)));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    std::filesystem::remove(tmp);
    throw Error(fmt::format("write_png: libpng failed writing {}", path.string()));
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 6);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.rgb.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) throw Error(fmt::format("write_png: cannot write {}", tmp.string()));
  std::filesystem::rename(tmp, path);
}

RgbImage read_png(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "rbe");
  if (f == nullptr) throw Error(fmt::format("read_png: cannot open {}: {}", path.string(), std::strerror(errno)));
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  RgbImage image;
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    throw Error(fmt::format("read_png: {} is not a readable PNG", path.string()));
  }
  png_init_io(png, f);
  png_read_info(png, info);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_palette_to_rgb(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  image.width = static_cast<int>(png_get_image_width(png, info));
  image.height = static_cast<int>(png_get_image_height(png, info));
  if (png_get_rowbytes(png, info) != static_cast<std::size_t>(image.width) * 3) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    throw Error(fmt::format("read_png: {} is not 8-bit RGB", path.string()));
  }
  image.rgb.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  for (int y = 0; y < image.height; ++y) {
    png_read_row(png, image.rgb.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) * 3,
                 nullptr);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return image;
}

ImageStatistics image_statistics(const RgbImage& image) {
  ImageStatistics s;
  const std::size_t n = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  if (n == 0) return s;
  double sum = 0;
  double sum2 = 0;
  std::size_t unlike = 0;
  const std::uint8_t* c = image.rgb.data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = image.rgb.data() + 3 * i;
    const double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    sum += l;
    sum2 += l * l;
    if (std::abs(p[0] - c[0]) > 16 || std::abs(p[1] - c[1]) > 16 || std::abs(p[2] - c[2]) > 16) ++unlike;
  }
  s.mean = sum / static_cast<double>(n);
  s.sd = std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - s.mean * s.mean));
  s.fraction_unlike_corner = static_cast<double>(unlike) / static_cast<double>(n);
  return s;
}

const char* photo_view_name(PhotoView view) {
  switch (view) {
    case PhotoView::iso: return "iso";
    case PhotoView::side: return "side";
    case PhotoView::top: return "top";
  }
  return "?";
}

// ---------------------------------------------------------------------------- EGL

namespace {

const char* egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error";
  }
}

// One display per process, initialised once and never terminated (eglTerminate would
// destroy every renderer's context on it).
EGLDisplay headless_display(std::string& tried) {
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  static EGLDisplay display = EGL_NO_DISPLAY;
  static std::string failure;
  static bool done = false;
  if (done) {
    tried = failure;
    return display;
  }
  done = true;
  struct Candidate {
    const char* name;
    EGLDisplay display;
  };
  Candidate candidates[] = {
      {"surfaceless", eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)},
      {"default", EGL_NO_DISPLAY},
  };
  for (Candidate& c : candidates) {
    if (std::strcmp(c.name, "default") == 0) c.display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (c.display == EGL_NO_DISPLAY) {
      failure += fmt::format("{}{} display: none", failure.empty() ? "" : "; ", c.name);
      continue;
    }
    EGLint major = 0;
    EGLint minor = 0;
    if (eglInitialize(c.display, &major, &minor) == EGL_TRUE) {
      display = c.display;
      failure.clear();
      return display;
    }
    failure += fmt::format("{}{} display: eglInitialize failed ({})", failure.empty() ? "" : "; ", c.name,
                           egl_error_name(eglGetError()));
  }
  tried = failure;
  return EGL_NO_DISPLAY;
}

}  // namespace

std::string headless_gl_problem() {
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  static std::string problem;
  static bool probed = false;
  if (probed) return problem;
  probed = true;
  std::string tried;
  const EGLDisplay display = headless_display(tried);
  if (display == EGL_NO_DISPLAY) {
    problem = "no EGL display (" + tried + ")";
    return problem;
  }
  const EGLint attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE,        8,
                               EGL_DEPTH_SIZE,   24,              EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config{};
  EGLint count = 0;
  if (eglChooseConfig(display, attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
    problem = "no EGL config for desktop OpenGL";
  } else if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    problem = "EGL cannot bind desktop OpenGL";
  } else {
    const EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) {
      problem = fmt::format("eglCreateContext failed ({})", egl_error_name(eglGetError()));
    } else {
      eglDestroyContext(display, context);
    }
  }
  return problem;
}

namespace {
constexpr double kShadowReach_m = 0.8;  // half the side of the square a shadow map covers
}  // namespace

struct RobotRenderer::Gl {
  EGLDisplay display{EGL_NO_DISPLAY};
  EGLContext context{EGL_NO_CONTEXT};
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context_mj;
  bool scene_made{false};
  bool context_made{false};
  // OpenGL's rows (bottom row first), kept from frame to frame: a video's thousands of
  // frames then allocate nothing per frame.
  std::vector<std::uint8_t> pixels_bottom_up;
};

RobotRenderer::RobotRenderer(const mjModel& model, const RenderOptions& options)
    : options_(options), gl_(std::make_unique<Gl>()) {
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192) {
    throw RangeError(fmt::format("RobotRenderer: image size {} x {} must be 16..8192", options.width, options.height));
  }
  std::string tried;
  gl_->display = headless_display(tried);
  if (gl_->display == EGL_NO_DISPLAY) throw RenderUnavailable("no EGL display (" + tried + ")");
  // Surfaceless Mesa offers pbuffer configs only (the default EGL_WINDOW_BIT finds none);
  // MuJoCo renders into its own framebuffer object, so no surface is ever made.
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                      EGL_RED_SIZE,   8,  EGL_GREEN_SIZE,      8,
                                      EGL_BLUE_SIZE,  8,  EGL_ALPHA_SIZE,      8,
                                      EGL_DEPTH_SIZE, 24, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                      EGL_NONE};
  EGLConfig config{};
  EGLint count = 0;
  if (eglChooseConfig(gl_->display, config_attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
    throw RenderUnavailable(fmt::format("no EGL config for desktop OpenGL ({})", egl_error_name(eglGetError())));
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    throw RenderUnavailable(fmt::format("EGL cannot bind desktop OpenGL ({})", egl_error_name(eglGetError())));
  }
  gl_->context = eglCreateContext(gl_->display, config, EGL_NO_CONTEXT, nullptr);
  if (gl_->context == EGL_NO_CONTEXT) {
    throw RenderUnavailable(fmt::format("eglCreateContext failed ({})", egl_error_name(eglGetError())));
  }
  if (eglMakeCurrent(gl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl_->context) != EGL_TRUE) {
    const EGLint e = eglGetError();
    eglDestroyContext(gl_->display, gl_->context);
    throw RenderUnavailable(fmt::format("eglMakeCurrent without a surface failed ({})", egl_error_name(e)));
  }
  using GetString = const unsigned char* (*)(unsigned int);
  if (auto get_string = reinterpret_cast<GetString>(eglGetProcAddress("glGetString"))) {
    const unsigned char* r = get_string(0x1F01 /* GL_RENDERER */);
    if (r != nullptr) gl_renderer_ = reinterpret_cast<const char*>(r);
  }

  model_ = mj_copyModel(nullptr, &model);
  if (model_ == nullptr) throw Error("RobotRenderer: mj_copyModel failed");
  model_->vis.global.offwidth = options.width;
  model_->vis.global.offheight = options.height;
  model_->vis.quality.offsamples = options.multisamples;
  // A directional light's shadow map covers +/- extent * shadowclip around the light's
  // ray (mjr_render); the floor plane makes the model's extent metres wide, so the map
  // is spread thin and shadow edges come out in steps. The light is moved to look at
  // the camera's aim (render_into), so +/- kShadowReach_m around it is enough.
  if (model_->stat.extent > 0) model_->vis.map.shadowclip = static_cast<float>(kShadowReach_m / model_->stat.extent);
  data_ = mj_makeData(model_);
  const int root_joint = mj_name2id(model_, mjOBJ_JOINT, "root");
  root_body_ = root_joint >= 0 ? model_->jnt_bodyid[root_joint] : 1;

  mjv_defaultScene(&gl_->scene);
  mjv_defaultCamera(&gl_->camera);
  mjv_defaultOption(&gl_->option);
  mjr_defaultContext(&gl_->context_mj);
  mjv_makeScene(model_, &gl_->scene, 4000);
  gl_->scene_made = true;
  // Text about 1/30 of the frame's height: legible in a 960 x 540 video and a printed photo.
  const int font = options.height >= 1000 ? mjFONTSCALE_200 : options.height >= 500 ? mjFONTSCALE_150
                                                                                     : mjFONTSCALE_100;
  mjr_makeContext(model_, &gl_->context_mj, font);
  gl_->context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->context_mj);
  if (gl_->context_mj.currentBuffer != mjFB_OFFSCREEN) throw RenderUnavailable("MuJoCo: no offscreen framebuffer");
  if (gl_->context_mj.offWidth < options.width || gl_->context_mj.offHeight < options.height) {
    throw RenderUnavailable(fmt::format("MuJoCo offscreen buffer {} x {} < {} x {}", gl_->context_mj.offWidth,
                                        gl_->context_mj.offHeight, options.width, options.height));
  }
  gl_->scene.flags[mjRND_SHADOW] = options.shadows ? 1 : 0;
  gl_->scene.flags[mjRND_REFLECTION] = 0;
  gl_->scene.flags[mjRND_SKYBOX] = 1;
  pose(model_->qpos0);
}

RobotRenderer::~RobotRenderer() {
  if (gl_->context_made) mjr_freeContext(&gl_->context_mj);
  if (gl_->scene_made) mjv_freeScene(&gl_->scene);
  if (data_ != nullptr) mj_deleteData(data_);
  if (model_ != nullptr) mj_deleteModel(model_);
  if (gl_->context != EGL_NO_CONTEXT) {
    eglMakeCurrent(gl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(gl_->display, gl_->context);
  }
}

void RobotRenderer::pose(const double* qpos) {
  std::copy(qpos, qpos + model_->nq, data_->qpos);
  mj_kinematics(model_, data_);
  mj_comPos(model_, data_);
  mj_camlight(model_, data_);
}

Eigen::Vector3d RobotRenderer::robot_centre_of_mass_m() const {
  const double* c = data_->subtree_com + 3 * root_body_;
  return {c[0], c[1], c[2]};
}

namespace {

constexpr double kScaleBarLength_m = 0.1;
constexpr int kScaleBarBlocks = 10;

// MuJoCo's free camera (mjv_updateScene): forward from azimuth and elevation, up in the
// vertical plane through it, right = forward x up.
struct CameraAxes {
  Eigen::Vector3d forward, up, right;
};
CameraAxes camera_axes(const CameraView& c) {
  const double az = c.azimuth_deg * M_PI / 180.0;
  const double el = c.elevation_deg * M_PI / 180.0;
  CameraAxes a;
  a.forward = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  a.up = Eigen::Vector3d(-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el));
  a.right = a.forward.cross(a.up);
  return a;
}

}  // namespace

std::vector<Eigen::Vector3d> RobotRenderer::robot_points_m() const {
  std::vector<Eigen::Vector3d> points;
  for (int g = 0; g < model_->ngeom; ++g) {
    const int body = model_->geom_bodyid[g];
    if (body == 0 || model_->body_rootid[body] != root_body_) continue;
    const Eigen::Vector3d p(data_->geom_xpos[3 * g], data_->geom_xpos[3 * g + 1], data_->geom_xpos[3 * g + 2]);
    const double* r = data_->geom_xmat + 9 * g;  // row-major: world = R * local
    const double* size = model_->geom_size + 3 * g;
    Eigen::Vector3d half;
    switch (model_->geom_type[g]) {
      case mjGEOM_BOX: half = Eigen::Vector3d(size[0], size[1], size[2]); break;
      case mjGEOM_CYLINDER: half = Eigen::Vector3d(size[0], size[0], size[1]); break;
      default: half = Eigen::Vector3d::Constant(model_->geom_rbound[g]);
    }
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d l((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                              (k & 4) ? half.z() : -half.z());
      points.emplace_back(p.x() + r[0] * l.x() + r[1] * l.y() + r[2] * l.z(),
                          p.y() + r[3] * l.x() + r[4] * l.y() + r[5] * l.z(),
                          p.z() + r[6] * l.x() + r[7] * l.y() + r[8] * l.z());
    }
  }
  return points;
}

// The bar lies on the floor across the line of sight, 30 mm in front of the robot's
// bounding box (towards the camera), centred on the box.
Eigen::Vector3d RobotRenderer::scale_bar_start_m(const CameraView& camera,
                                                 const std::vector<Eigen::Vector3d>& points) const {
  const double az = camera.azimuth_deg * M_PI / 180.0;
  const Eigen::Vector3d towards_camera(-std::cos(az), -std::sin(az), 0.0);
  const Eigen::Vector3d across(std::sin(az), -std::cos(az), 0.0);  // the image's right
  double near = -1e9, lo = 1e9, hi = -1e9;
  for (const Eigen::Vector3d& p : points) {
    near = std::max(near, p.dot(towards_camera));
    lo = std::min(lo, p.dot(across));
    hi = std::max(hi, p.dot(across));
  }
  // Horizontal position from the two floor axes; the height is the floor's (z = 0).
  return towards_camera * (near + 0.033) + across * (0.5 * (lo + hi) - kScaleBarLength_m / 2);
}

CameraView RobotRenderer::framed_camera(CameraView camera, double fill) const {
  return framed_camera(camera, fill, robot_points_m());
}

CameraView RobotRenderer::framed_camera(CameraView camera, double fill,
                                        const std::vector<Eigen::Vector3d>& robot_points) const {
  const CameraAxes axes = camera_axes(camera);
  std::vector<Eigen::Vector3d> points = robot_points;
  if (points.empty()) points.push_back(robot_centre_of_mass_m());
  if (options_.scale_bar) {
    const Eigen::Vector3d start = scale_bar_start_m(camera, robot_points);
    camera.scale_bar_start_m = start;
    const double az = camera.azimuth_deg * M_PI / 180.0;
    const Eigen::Vector3d across(std::sin(az), -std::cos(az), 0.0);
    points.push_back(start);
    points.push_back(start + across * kScaleBarLength_m);
    points.push_back(start + across * (kScaleBarLength_m + 0.06));  // its text
  }
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Vector3d lookat = 0.5 * (lo + hi);
  const double ty = std::tan(0.5 * model_->vis.global.fovy * M_PI / 180.0);
  const double tx = ty * static_cast<double>(options_.width) / static_cast<double>(options_.height);
  double distance = 1.0;
  // Distance so that every point is inside fill of the frame, then the aim moved to the
  // middle of the points' image; a few rounds settle both.
  for (int round = 0; round < 6; ++round) {
    distance = 0.05;
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d v = p - lookat;
      const double z = v.dot(axes.forward);
      distance = std::max({distance, std::abs(v.dot(axes.right)) / (fill * tx) - z,
                           std::abs(v.dot(axes.up)) / (fill * ty) - z});
    }
    double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d v = p - lookat;
      const double depth = distance + v.dot(axes.forward);
      x_lo = std::min(x_lo, v.dot(axes.right) / depth);
      x_hi = std::max(x_hi, v.dot(axes.right) / depth);
      y_lo = std::min(y_lo, v.dot(axes.up) / depth);
      y_hi = std::max(y_hi, v.dot(axes.up) / depth);
    }
    lookat += distance * (0.5 * (x_lo + x_hi) * axes.right + 0.5 * (y_lo + y_hi) * axes.up);
  }
  camera.lookat_m = lookat;
  camera.distance_m = distance;
  return camera;
}

CameraView RobotRenderer::photo_camera(PhotoView view, double fill) const {
  CameraView c;
  switch (view) {
    case PhotoView::iso:
      c.azimuth_deg = 120.0;
      c.elevation_deg = -30.0;
      break;
    case PhotoView::side:
      c.azimuth_deg = 90.0;
      c.elevation_deg = -8.0;
      break;
    case PhotoView::top:
      c.azimuth_deg = 90.0;
      c.elevation_deg = -89.0;
      break;
  }
  return framed_camera(c, fill);
}

void RobotRenderer::add_scale_bar(const CameraView& camera) {
  mjvScene& scene = gl_->scene;
  const double az = camera.azimuth_deg * M_PI / 180.0;
  const Eigen::Vector3d across(std::sin(az), -std::cos(az), 0.0);
  const Eigen::Vector3d start = camera.scale_bar_start_m ? *camera.scale_bar_start_m
                                                         : scale_bar_start_m(camera, robot_points_m());
  const double block = kScaleBarLength_m / kScaleBarBlocks;
  const mjtNum size[3] = {block / 2, 0.003, 0.0015};
  // Block frame: x along the bar, z up.
  const Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(across);
  const mjtNum mat[9] = {across.x(), y.x(), 0, across.y(), y.y(), 0, 0, 0, 1};
  for (int k = 0; k < kScaleBarBlocks && scene.ngeom < scene.maxgeom; ++k) {
    const Eigen::Vector3d c = start + across * (block * (k + 0.5)) + Eigen::Vector3d(0, 0, 0.0017);
    const mjtNum pos[3] = {c.x(), c.y(), c.z()};
    const float dark[4] = {0.05f, 0.05f, 0.05f, 1.0f};
    const float light[4] = {0.97f, 0.97f, 0.97f, 1.0f};
    mjvGeom* g = scene.geoms + scene.ngeom++;
    mjv_initGeom(g, mjGEOM_BOX, size, pos, mat, k % 2 == 0 ? dark : light);
  }
}

namespace {

// Where a world point lands in the image: pixels from the left and from the BOTTOM
// (OpenGL's rows); false behind the camera.
bool project(const CameraView& camera, double fovy_deg, int width, int height, const Eigen::Vector3d& p,
             double& x_px, double& y_px) {
  const CameraAxes axes = camera_axes(camera);
  const Eigen::Vector3d eye = camera.lookat_m - camera.distance_m * axes.forward;
  const Eigen::Vector3d v = p - eye;
  const double z = v.dot(axes.forward);
  if (z <= 1e-6) return false;
  const double ty = std::tan(0.5 * fovy_deg * M_PI / 180.0);
  const double tx = ty * static_cast<double>(width) / static_cast<double>(height);
  x_px = 0.5 * width * (1.0 + v.dot(axes.right) / (z * tx));
  y_px = 0.5 * height * (1.0 + v.dot(axes.up) / (z * ty));
  return true;
}

int text_width_px(const mjrContext& con, const std::string& text, bool big) {
  int w = 0;
  for (unsigned char ch : text) w += big ? con.charWidthBig[ch] : con.charWidth[ch];
  return w;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

// A dark label with white text centred on (x, y) (pixels from the bottom left).
void draw_label(const mjrContext& con, const std::string& text, double x, double y, int width, int height) {
  const int w = text_width_px(con, text, false) + 10;
  const int h = con.charHeight + 6;
  const int left = std::clamp(static_cast<int>(std::lround(x)) - w / 2, 0, std::max(0, width - w));
  const int bottom = std::clamp(static_cast<int>(std::lround(y)) - h / 2, 0, std::max(0, height - h));
  mjr_label(mjrRect{left, bottom, w, h}, mjFONT_NORMAL, text.c_str(), 0.08f, 0.08f, 0.10f, 0.65f, 1.0f, 1.0f,
            1.0f, &con);
}

}  // namespace

void RobotRenderer::draw_labels(const CameraView& camera) {
  const double fovy = model_->vis.global.fovy;
  if (options_.module_labels) {
    const std::size_t prefix = std::strlen(kLabelSitePrefix);
    for (int s = 0; s < model_->nsite; ++s) {
      const char* name = model_->names + model_->name_siteadr[s];
      if (std::strncmp(name, kLabelSitePrefix, prefix) != 0) continue;
      const Eigen::Vector3d p(data_->site_xpos[3 * s], data_->site_xpos[3 * s + 1], data_->site_xpos[3 * s + 2]);
      double x = 0, y = 0;
      if (project(camera, fovy, options_.width, options_.height, p, x, y)) {
        draw_label(gl_->context_mj, name + prefix, x, y, options_.width, options_.height);
      }
    }
  }
  if (options_.scale_bar) {
    const double az = camera.azimuth_deg * M_PI / 180.0;
    const Eigen::Vector3d across(std::sin(az), -std::cos(az), 0.0);
    const Eigen::Vector3d start = camera.scale_bar_start_m ? *camera.scale_bar_start_m
                                                           : scale_bar_start_m(camera, robot_points_m());
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    if (project(camera, fovy, options_.width, options_.height, start, x0, y0) &&
        project(camera, fovy, options_.width, options_.height, start + across * kScaleBarLength_m, x1, y1)) {
      const std::string text = fmt::format("{:.0f} mm", kScaleBarLength_m * 1e3);
      const double w = text_width_px(gl_->context_mj, text, false) + 10;
      draw_label(gl_->context_mj, text, x1 + 0.5 * w + 8, y1, options_.width, options_.height);
    }
  }
}

void RobotRenderer::draw_overlay(const std::string& left, const std::string& right) {
  const mjrContext& con = gl_->context_mj;
  const std::vector<std::string> keys = split_lines(left);
  const std::vector<std::string> values = split_lines(right);
  const std::size_t rows = std::max(keys.size(), values.size());
  const bool big = false;
  int key_w = 0, value_w = 0;
  for (const std::string& k : keys) key_w = std::max(key_w, text_width_px(con, k, big));
  for (const std::string& v : values) value_w = std::max(value_w, text_width_px(con, v, big));
  const int pad = std::max(6, con.charHeight / 3);
  const int line = con.charHeight + pad / 2;
  const int gap = 2 * pad;
  const int w = pad + key_w + gap + value_w + pad;
  const int h = pad + static_cast<int>(rows) * line + pad / 2;
  const int margin = pad;
  const mjrRect panel{margin, options_.height - margin - h, w, h};
  mjr_rectangle(panel, 0.04f, 0.05f, 0.07f, 0.8f);  // leaves the viewport on the panel
  for (std::size_t r = 0; r < rows; ++r) {
    const double y = static_cast<double>(h - pad - static_cast<int>(r + 1) * line + pad / 2) / h;
    if (r < keys.size()) {
      mjr_text(mjFONT_NORMAL, keys[r].c_str(), &con, static_cast<float>(pad) / static_cast<float>(w), static_cast<float>(y), 0.75f,
               0.80f, 0.86f);
    }
    if (r < values.size()) {
      mjr_text(mjFONT_NORMAL, values[r].c_str(), &con, static_cast<float>(pad + key_w + gap) / static_cast<float>(w),
               static_cast<float>(y), 1.0f, 1.0f, 1.0f);
    }
  }
}

RgbImage RobotRenderer::render(const CameraView& camera, const std::string& overlay_left,
                               const std::string& overlay_right) {
  RgbImage image;
  render_into(image, camera, overlay_left, overlay_right);
  return image;
}

void RobotRenderer::render_into(RgbImage& image, const CameraView& camera, const std::string& overlay_left,
                                const std::string& overlay_right) {
  mjvCamera& cam = gl_->camera;
  cam.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) cam.lookat[k] = camera.lookat_m[k];
  cam.distance = camera.distance_m;
  cam.azimuth = camera.azimuth_deg;
  cam.elevation = camera.elevation_deg;
  // Directional lights shine from 3 m away onto the camera's aim (their shadow maps are
  // centred on their ray): only the light's position changes, not its direction.
  for (int l = 0; l < model_->nlight; ++l) {
    if (!model_->light_directional[l]) continue;
    Eigen::Vector3d dir(model_->light_dir[3 * l], model_->light_dir[3 * l + 1], model_->light_dir[3 * l + 2]);
    dir.normalize();
    const Eigen::Vector3d pos = camera.lookat_m - 3.0 * dir;
    for (int k = 0; k < 3; ++k) model_->light_pos[3 * l + k] = pos[k];
  }
  mj_camlight(model_, data_);
  mjv_updateScene(model_, data_, &gl_->option, nullptr, &cam, mjCAT_ALL, &gl_->scene);
  if (options_.scale_bar) add_scale_bar(camera);
  const mjrRect viewport{0, 0, options_.width, options_.height};
  mjr_render(viewport, &gl_->scene, &gl_->context_mj);
  draw_labels(camera);
  if (!overlay_left.empty() || !overlay_right.empty()) draw_overlay(overlay_left, overlay_right);
  image.width = options_.width;
  image.height = options_.height;
  const std::size_t row = static_cast<std::size_t>(options_.width) * 3;
  std::vector<std::uint8_t>& bottom_up = gl_->pixels_bottom_up;
  bottom_up.resize(row * static_cast<std::size_t>(options_.height));
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &gl_->context_mj);
  image.rgb.resize(bottom_up.size());
  for (int y = 0; y < options_.height; ++y) {
    std::memcpy(image.rgb.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(options_.height - 1 - y) * row, row);
  }
}

RgbImage photograph_mjcf(const std::string& mjcf, PhotoView view, int width, int height) {
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  std::unique_ptr<mjModel, ModelDeleter> model(load_mjcf_model(mjcf));
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.multisamples = 4;
  options.shadows = true;
  options.module_labels = true;
  options.scale_bar = true;
  RobotRenderer renderer(*model, options);
  return renderer.render(renderer.photo_camera(view));
}

}  // namespace dofbox

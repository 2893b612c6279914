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
  data_ = mj_makeData(model_);
  const int root_joint = mj_name2id(model_, mjOBJ_JOINT, "root");
  root_body_ = root_joint >= 0 ? model_->jnt_bodyid[root_joint] : 1;

  mjv_defaultScene(&gl_->scene);
  mjv_defaultCamera(&gl_->camera);
  mjv_defaultOption(&gl_->option);
  mjr_defaultContext(&gl_->context_mj);
  mjv_makeScene(model_, &gl_->scene, 2000);
  gl_->scene_made = true;
  const int font = options.height >= 1000 ? mjFONTSCALE_200 : options.height >= 700 ? mjFONTSCALE_150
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
  if (options.module_labels) gl_->option.label = mjLABEL_BODY;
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

double RobotRenderer::framing_distance_m() const {
  const Eigen::Vector3d c = robot_centre_of_mass_m();
  double radius = 0.05;
  for (int g = 0; g < model_->ngeom; ++g) {
    const int body = model_->geom_bodyid[g];
    if (body == 0 || model_->body_rootid[body] != root_body_) continue;
    const Eigen::Vector3d p(data_->geom_xpos[3 * g], data_->geom_xpos[3 * g + 1], data_->geom_xpos[3 * g + 2]);
    radius = std::max(radius, (p - c).norm() + model_->geom_rbound[g]);
  }
  const double half_fov = 0.5 * model_->vis.global.fovy * M_PI / 180.0;
  // The bounding sphere fits the frame's height at 1 / sin; the pictures are wider than
  // tall and designs are mostly flat, so 0.8 of that still shows all of the robot.
  return 0.8 * radius / std::sin(half_fov);
}

CameraView RobotRenderer::photo_camera(PhotoView view) const {
  CameraView c;
  c.lookat_m = robot_centre_of_mass_m();
  c.distance_m = framing_distance_m();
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
  return c;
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
  mjv_updateScene(model_, data_, &gl_->option, nullptr, &cam, mjCAT_ALL, &gl_->scene);
  const mjrRect viewport{0, 0, options_.width, options_.height};
  mjr_render(viewport, &gl_->scene, &gl_->context_mj);
  if (!overlay_left.empty() || !overlay_right.empty()) {
    mjr_overlay(mjFONT_BIG, mjGRID_TOPLEFT, viewport, overlay_left.c_str(), overlay_right.c_str(),
                &gl_->context_mj);
  }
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
  RobotRenderer renderer(*model, options);
  return renderer.render(renderer.photo_camera(view));
}

}  // namespace dofbox

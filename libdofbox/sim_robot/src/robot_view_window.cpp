#include "dofbox/sim_robot/robot_view_window.hpp"

#define GLFW_INCLUDE_NONE  // MuJoCo loads the GL functions; no GL header needed here
#include <GLFW/glfw3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <future>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/sim_robot/overlay_lines.hpp"
#include "dofbox/sim_robot/robot_world.hpp"
#include "gl_libraries_kept_loaded.hpp"

namespace dofbox {
namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using SharedModel = std::shared_ptr<const mjModel>;
using WallClock = std::chrono::steady_clock;

// GLFW reports errors through a callback; the last one is the one-line reason.
std::mutex glfw_error_mutex;
std::string glfw_last_error;
void remember_glfw_error(int code, const char* description) {
  std::lock_guard lock(glfw_error_mutex);
  glfw_last_error = fmt::format("{} (GLFW error 0x{:x})", description != nullptr ? description : "?", code);
}
std::string last_glfw_error() {
  std::lock_guard lock(glfw_error_mutex);
  return glfw_last_error.empty() ? std::string("unknown GLFW error") : glfw_last_error;
}

// The ghost's colour: a pale translucent white over the module colours, so the
// commanded pose reads as a shadow of what the robot is told.
constexpr float kGhostRgba[4] = {0.92F, 0.94F, 1.0F, 0.35F};
// Where the robot follows its commands the ghost's faces lie on the real pose's and the
// depth test picks between them pixel by pixel (z-fighting: a flickering pattern). The
// ghost is drawn this much larger all round, a translucent shell around the real box.
constexpr float kGhostInflation_m = 0.002F;

}  // namespace

struct RobotViewWindow::Impl {
  ViewOptions options;

  // Producer side (offer, annotate), under `mutex`.
  mutable std::mutex mutex;
  std::condition_variable closed_cv;
  const mjModel* last_world_model{nullptr};
  SharedModel model_copy;
  struct Pose {
    SharedModel model;
    std::vector<double> qpos;
    std::vector<double> ghost_qpos;  // empty: no ghost
    double time_s{};
  } latest;
  bool fresh{false};
  OverlayLines lines;
  std::int64_t offered{0};
  std::int64_t frames{0};
  ViewCamera drawn_camera{};  // the camera of the last frame drawn (under mutex)
  WallClock::time_point first_frame{};
  WallClock::time_point last_frame{};
  std::string gl_renderer;
  std::string problem;  // screenshot failure
  bool open{false};
  std::atomic<bool> stop{false};

  std::thread thread;

  // Window-thread state.
  GLFWwindow* window{nullptr};
  struct Camera {
    double azimuth_deg{120.0};
    double elevation_deg{-25.0};
    double distance_m{1.0};
    double lookat[3]{0, 0, 0};
    bool framed{false};  // false: frame the robot at the next pose (start, R)
  } camera;
  bool dragging{false};
  // The cursor as the events say it was, in their order. Not glfwGetCursorPos: on X11
  // that asks the server where the pointer is NOW, so when a slow frame leaves a press,
  // the drag's motions and the release to one glfwPollEvents, a drag anchored there
  // cancels itself out (seen under load: a 360 px drag turned the view by 0 deg).
  bool cursor_seen{false};
  double drag_x{};
  double drag_y{};
  bool camera_changed{false};

  void run(std::promise<std::string>& started) {
    glfwSetErrorCallback(remember_glfw_error);
    if (glfwInit() != GLFW_TRUE) {
      started.set_value(fmt::format("no display for a window ({})", last_glfw_error()));
      return;
    }
    glfwWindowHint(GLFW_SAMPLES, 0);  // multisampling costs a lot on a software rasteriser
    window = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (window == nullptr) {
      const std::string why = last_glfw_error();
      glfwTerminate();
      started.set_value(fmt::format("cannot open a window ({})", why));
      return;
    }
    glfwMakeContextCurrent(window);
    detail::keep_gl_libraries_loaded_for_leak_check();  // sanitized builds only: why in its header
    glfwSwapInterval(0);  // pacing is ours (max_frames_per_s); vsync would block a frame
    glfwSetWindowUserPointer(window, this);
    glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int) {
      auto* self = static_cast<Impl*>(glfwGetWindowUserPointer(w));
      if (button != GLFW_MOUSE_BUTTON_LEFT) return;
      self->dragging = action == GLFW_PRESS;
      if (!self->cursor_seen) {  // no motion seen yet: the best there is
        glfwGetCursorPos(w, &self->drag_x, &self->drag_y);
        self->cursor_seen = true;
      }
    });
    glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
      auto* self = static_cast<Impl*>(glfwGetWindowUserPointer(w));
      const bool anchored = self->cursor_seen;
      self->cursor_seen = true;
      if (!self->dragging || !anchored) {
        self->drag_x = x;
        self->drag_y = y;
        return;
      }
      // A drag across the window's width turns the view half a turn.
      int width = 1;
      int height = 1;
      glfwGetWindowSize(w, &width, &height);
      self->camera.azimuth_deg -= 180.0 * (x - self->drag_x) / std::max(1, width);
      self->camera.elevation_deg =
          std::clamp(self->camera.elevation_deg - 90.0 * (y - self->drag_y) / std::max(1, height), -89.0, 89.0);
      self->drag_x = x;
      self->drag_y = y;
      self->camera_changed = true;
    });
    glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) {
      auto* self = static_cast<Impl*>(glfwGetWindowUserPointer(w));
      self->camera.distance_m = std::clamp(self->camera.distance_m * std::exp(-0.1 * dy), 0.05, 50.0);
      self->camera_changed = true;
    });
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
      auto* self = static_cast<Impl*>(glfwGetWindowUserPointer(w));
      if (action != GLFW_PRESS) return;
      if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) glfwSetWindowShouldClose(w, GLFW_TRUE);
      if (key == GLFW_KEY_R) {
        self->camera.framed = false;
        self->camera_changed = true;
      }
    });
    {
      std::lock_guard lock(mutex);
      open = true;
      // glGetString through GLFW's loader: sim_robot links no OpenGL library for it.
      using GetString = const unsigned char* (*)(unsigned int);
      if (auto get_string = reinterpret_cast<GetString>(glfwGetProcAddress("glGetString"))) {
        if (const unsigned char* r = get_string(0x1F01 /* GL_RENDERER */)) gl_renderer = reinterpret_cast<const char*>(r);
      }
    }
    started.set_value({});
    draw_loop();
  }

  void draw_loop() {
    mjvScene scene;
    mjvCamera cam;
    mjvOption option;
    mjrContext context;
    mjv_defaultScene(&scene);
    mjv_defaultCamera(&cam);
    mjv_defaultOption(&option);
    mjr_defaultContext(&context);
    bool made = false;
    const mjModel* drawn_model = nullptr;
    SharedModel hold;
    struct DataDeleter {
      void operator()(mjData* d) const { mj_deleteData(d); }
    };
    std::unique_ptr<mjData, DataDeleter> data;
    std::unique_ptr<mjData, DataDeleter> ghost;
    int root_body = 1;
    Pose pose;
    bool have_pose = false;
    bool screenshot_done = options.screenshot.empty();
    const auto period = std::chrono::duration_cast<WallClock::duration>(
        std::chrono::duration<double>(1.0 / std::max(1.0, options.max_frames_per_s)));
    WallClock::time_point last_draw{};
    auto free_gl = [&] {
      if (made) {
        mjr_freeContext(&context);
        mjv_freeScene(&scene);
        made = false;
      }
    };
    auto draw = [&](bool capture) {
      if (pose.model.get() != drawn_model) {
        free_gl();
        mjv_defaultScene(&scene);
        mjr_defaultContext(&context);
        mjv_makeScene(pose.model.get(), &scene, 4000);
        mjr_makeContext(pose.model.get(), &context, mjFONTSCALE_100);
        made = true;
        scene.flags[mjRND_SHADOW] = 0;
        scene.flags[mjRND_REFLECTION] = 0;
        scene.flags[mjRND_SKYBOX] = 1;
        drawn_model = pose.model.get();
        hold = pose.model;
        data.reset(mj_makeData(drawn_model));
        ghost.reset(mj_makeData(drawn_model));
        const int root_joint = mj_name2id(drawn_model, mjOBJ_JOINT, "root");
        root_body = root_joint >= 0 ? drawn_model->jnt_bodyid[root_joint] : 1;
      }
      const mjModel* m = drawn_model;
      std::copy(pose.qpos.begin(), pose.qpos.end(), data->qpos);
      mj_kinematics(m, data.get());
      mj_comPos(m, data.get());
      mj_camlight(m, data.get());
      const double* com = data->subtree_com + 3 * root_body;
      if (!camera.framed) {
        // The framing of the photos and videos: the bounding sphere of the robot.
        double radius = 0.05;
        for (int g = 0; g < m->ngeom; ++g) {
          const int body = m->geom_bodyid[g];
          if (body == 0 || m->body_rootid[body] != root_body) continue;
          const double* p = data->geom_xpos + 3 * g;
          const double d = std::sqrt((p[0] - com[0]) * (p[0] - com[0]) + (p[1] - com[1]) * (p[1] - com[1]) +
                                     (p[2] - com[2]) * (p[2] - com[2]));
          radius = std::max(radius, d + m->geom_rbound[g]);
        }
        camera.distance_m = 0.8 * radius / std::sin(0.5 * m->vis.global.fovy * M_PI / 180.0);
        camera.azimuth_deg = 120.0;
        camera.elevation_deg = -25.0;
        for (int k = 0; k < 3; ++k) camera.lookat[k] = com[k];
        camera.framed = true;
      } else {
        // Follow the robot's centre of mass (horizontally), with a short lag.
        const double a = 0.1;
        camera.lookat[0] += a * (com[0] - camera.lookat[0]);
        camera.lookat[1] += a * (com[1] - camera.lookat[1]);
      }
      cam.type = mjCAMERA_FREE;
      for (int k = 0; k < 3; ++k) cam.lookat[k] = camera.lookat[k];
      cam.distance = camera.distance_m;
      cam.azimuth = camera.azimuth_deg;
      cam.elevation = camera.elevation_deg;
      mjv_updateScene(m, data.get(), &option, nullptr, &cam, mjCAT_ALL, &scene);
      if (!pose.ghost_qpos.empty()) {
        std::copy(pose.ghost_qpos.begin(), pose.ghost_qpos.end(), ghost->qpos);
        mj_kinematics(m, ghost.get());
        const int before = scene.ngeom;
        mjv_addGeoms(m, ghost.get(), &option, nullptr, mjCAT_DYNAMIC, &scene);
        for (int g = before; g < scene.ngeom; ++g) {
          mjvGeom& geom = scene.geoms[g];
          std::copy(std::begin(kGhostRgba), std::end(kGhostRgba), geom.rgba);
          geom.label[0] = '\0';
          // Primitive shapes carry their half sizes (a mesh's are a scale: left as is).
          if (geom.type == mjGEOM_BOX || geom.type == mjGEOM_SPHERE || geom.type == mjGEOM_CAPSULE ||
              geom.type == mjGEOM_CYLINDER || geom.type == mjGEOM_ELLIPSOID) {
            for (float& half : geom.size) half += kGhostInflation_m;
          }
        }
      }
      int width = 0;
      int height = 0;
      glfwGetFramebufferSize(window, &width, &height);
      const mjrRect viewport{0, 0, width, height};
      mjr_setBuffer(mjFB_WINDOW, &context);
      mjr_render(viewport, &scene, &context);
      std::string left = "time";
      std::string right = fmt::format("{:.2f} s", pose.time_s);
      {
        std::lock_guard lock(mutex);
        lines.append_to(left, right);
      }
      left += "\n ";
      right += "\nleft drag: orbit, wheel: zoom, R: reset, Q: close";
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, left.c_str(), right.c_str(), &context);
      if (capture) {
        RgbImage image;
        image.width = width;
        image.height = height;
        const std::size_t row = static_cast<std::size_t>(width) * 3;
        std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(height));
        mjr_readPixels(bottom_up.data(), nullptr, viewport, &context);
        image.rgb.resize(bottom_up.size());
        for (int y = 0; y < height; ++y) {
          std::memcpy(image.rgb.data() + static_cast<std::size_t>(y) * row,
                      bottom_up.data() + static_cast<std::size_t>(height - 1 - y) * row, row);
        }
        try {
          write_png(options.screenshot, image);
        } catch (const std::exception& e) {
          std::lock_guard lock(mutex);
          problem = e.what();
        }
      }
      glfwSwapBuffers(window);
      const auto now = WallClock::now();
      std::lock_guard lock(mutex);
      if (frames == 0) first_frame = now;
      last_frame = now;
      ++frames;
      drawn_camera = {camera.azimuth_deg, camera.elevation_deg, camera.distance_m};
    };

    // Waits until the next frame is due (one period after the last one began), not a
    // whole period after it ended: waiting a full period after each draw made the rate
    // 1 / (period + drawing time), 18 frames/s instead of 30 under llvmpipe. With no new
    // pose to draw it looks again soon, for one may come at any moment.
    constexpr double kLookAgain_s = 0.005;
    double wait_s = std::chrono::duration<double>(period).count();
    while (!stop.load() && glfwWindowShouldClose(window) == GLFW_FALSE) {
      glfwWaitEventsTimeout(std::max(wait_s, 1e-4));
      const auto now = WallClock::now();
      if (now - last_draw < period) {
        wait_s = std::chrono::duration<double>(last_draw + period - now).count();
        continue;
      }
      wait_s = kLookAgain_s;
      bool got = false;
      {
        std::lock_guard lock(mutex);
        if (fresh) {
          pose = latest;  // a copy: offer() fills `latest` again meanwhile
          fresh = false;
          got = true;
        }
      }
      if (got) have_pose = true;
      if (!have_pose || (!got && !camera_changed)) continue;
      camera_changed = false;
      last_draw = now;
      std::int64_t drawn = 0;
      {
        std::lock_guard lock(mutex);
        drawn = frames;
      }
      const bool capture = !screenshot_done && options.screenshot_after_frames > 0 &&
                           drawn + 1 >= options.screenshot_after_frames;
      draw(capture);
      if (capture) {
        screenshot_done = true;
        glfwSetWindowShouldClose(window, GLFW_TRUE);
      }
    }
    // Asked to close with a screenshot still due (screenshot_after_frames 0: "at the
    // end"): the newest pose, drawn once more and read back.
    if (!screenshot_done) {
      {
        std::lock_guard lock(mutex);
        if (fresh) {
          pose = latest;
          have_pose = true;
        }
      }
      if (have_pose) {
        draw(true);
      } else {
        std::lock_guard lock(mutex);
        problem = fmt::format("no screenshot {}: the window never had a pose to draw", options.screenshot.string());
      }
    }
    free_gl();
    glfwDestroyWindow(window);
    window = nullptr;
    glfwTerminate();
    std::lock_guard lock(mutex);
    open = false;
    closed_cv.notify_all();
  }
};

RobotViewWindow::RobotViewWindow(ViewOptions options) : impl_(std::make_unique<Impl>()) {
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192) {
    throw RangeError(fmt::format("RobotViewWindow: size {} x {} must be 16..8192", options.width, options.height));
  }
  if (!(options.max_frames_per_s > 0.0)) throw RangeError("RobotViewWindow: max_frames_per_s must be > 0");
  if (options.screenshot_after_frames < 0) throw RangeError("RobotViewWindow: screenshot_after_frames must be >= 0");
  impl_->options = std::move(options);
  std::promise<std::string> started;
  std::future<std::string> result = started.get_future();
  impl_->thread = std::thread([this, &started] { impl_->run(started); });
  const std::string problem = result.get();
  if (!problem.empty()) {
    impl_->thread.join();
    throw ViewUnavailable(problem);
  }
}

RobotViewWindow::~RobotViewWindow() {
  try {
    close();
  } catch (...) {
  }
}

void RobotViewWindow::offer(const RobotWorld& world, double time_s, const RobotWorld* ghost) {
  std::lock_guard lock(impl_->mutex);
  if (!impl_->open) return;
  ++impl_->offered;
  const mjModel* m = &world.model();
  if (m != impl_->last_world_model) {
    impl_->last_world_model = m;
    impl_->model_copy = SharedModel(mj_copyModel(nullptr, m), ModelDeleter{});
  }
  Impl::Pose& p = impl_->latest;
  p.model = impl_->model_copy;
  p.qpos.assign(world.data().qpos, world.data().qpos + m->nq);
  if (ghost != nullptr && ghost->model().nq == m->nq) {
    p.ghost_qpos.assign(ghost->data().qpos, ghost->data().qpos + m->nq);
  } else {
    p.ghost_qpos.clear();
  }
  p.time_s = time_s;
  impl_->fresh = true;
}

void RobotViewWindow::annotate(const std::string& key, const std::string& text) {
  std::lock_guard lock(impl_->mutex);
  impl_->lines.set(key, text);
}

bool RobotViewWindow::is_open() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->open;
}

void RobotViewWindow::wait_until_closed() {
  std::unique_lock lock(impl_->mutex);
  impl_->closed_cv.wait(lock, [&] { return !impl_->open; });
}

void RobotViewWindow::close() {
  impl_->stop = true;
  // The window thread sees `stop` within one frame period (glfwWaitEventsTimeout).
  if (impl_->thread.joinable()) impl_->thread.join();
  std::lock_guard lock(impl_->mutex);
  if (!impl_->problem.empty()) {
    std::string p = std::move(impl_->problem);
    impl_->problem.clear();
    throw Error("view: " + p);
  }
}

ViewCamera RobotViewWindow::camera() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->drawn_camera;
}

std::int64_t RobotViewWindow::frames_drawn() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->frames;
}

std::int64_t RobotViewWindow::poses_offered() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->offered;
}

double RobotViewWindow::drawing_span_s() const {
  std::lock_guard lock(impl_->mutex);
  if (impl_->frames < 2) return 0.0;
  return std::chrono::duration<double>(impl_->last_frame - impl_->first_frame).count();
}

std::string RobotViewWindow::gl_renderer() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->gl_renderer;
}

}  // namespace dofbox

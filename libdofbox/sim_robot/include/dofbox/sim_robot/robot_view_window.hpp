#pragma once
// A live 3D view of the robot (issue 11, item 4): a GLFW window drawing the robot
// with MuJoCo's renderer, in the look of the photos and videos (robot_look.hpp).
//
//   RobotViewWindow view({.title = "ex09_gait_control"});   // throws ViewUnavailable
//   bench.set_step_observer([&](const RobotWorld& w, double t) { view.offer(w, t); });
//   ...
//   view.close();
//
// Threads: an OpenGL context is current on one thread, and GLFW wants every call on
// one thread, so the window, its context and every GLFW call live on a thread of
// the window's own. offer() only copies the joint positions (qpos) into a slot that
// the window thread takes the newest of when it draws: a frame the window has no time
// for is dropped, offer() never waits for drawing, so the physics and the results are
// the same with or without the window.
//
// The mouse: left drag orbits, the wheel zooms; R resets the camera (the view that
// frames the robot, following it); Esc, Q or closing the window closes it (the
// program goes on: is_open() turns false and offers are ignored).
//
// A ghost: offer() may also give a second pose (the commanded one at a real bench),
// drawn translucent over the first (the measured one), 2 mm larger all round so that
// where the two coincide their faces do not fight for the same pixels (z-fighting).
//
// Drawing: at most max_frames_per_s, a frame due one period after the last one began.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "dofbox/sim_robot/robot_renderer.hpp"

namespace dofbox {

class RobotWorld;

/// No window can be opened (no display, no GLFW, no OpenGL). what() is one line.
class ViewUnavailable : public Error {
 public:
  using Error::Error;
};

struct ViewOptions {
  int width{960};
  int height{540};
  std::string title{"dofbox-view"};
  /// Most frames drawn per wall second: the window shares the machine's cores with the
  /// simulation, so it draws no faster than a person can watch.
  double max_frames_per_s{30.0};
  /// Screenshot: after `screenshot_after_frames` frames with a robot in them, the window
  /// writes its picture (the back buffer, glReadPixels) to `screenshot` as a PNG and
  /// closes. Empty: no screenshot.
  std::filesystem::path screenshot;
  std::int64_t screenshot_after_frames{30};
};

/// The live view's camera: orbit angles and distance from the point it looks at.
struct ViewCamera {
  double azimuth_deg{0.0};
  double elevation_deg{0.0};
  double distance_m{0.0};
};

class RobotViewWindow {
 public:
  /// Opens the window on its own thread and waits until it is shown. Throws
  /// ViewUnavailable (one line: no display, GLFW or OpenGL failed), RangeError on bad
  /// options.
  explicit RobotViewWindow(ViewOptions options = {});
  /// Closes the window (as close()).
  ~RobotViewWindow();
  RobotViewWindow(const RobotViewWindow&) = delete;
  RobotViewWindow& operator=(const RobotViewWindow&) = delete;

  /// The world's pose at `time_s` (any thread, never blocks on drawing). `ghost`, when
  /// given, is a second pose of the same robot drawn translucent. A new world (another
  /// model, e.g. after RobotBench::restart()) may come at any call.
  void offer(const RobotWorld& world, double time_s, const RobotWorld* ghost = nullptr);
  /// Overlay line `key` shows `text` from the next frame on (any thread).
  void annotate(const std::string& key, const std::string& text);

  /// False once the person closed the window (or the screenshot was written).
  bool is_open() const;
  /// Blocks until the window closed (by the person, or after its screenshot).
  void wait_until_closed();
  /// Closes the window and ends its thread. Idempotent. Throws Error when the
  /// screenshot could not be written.
  void close();

  /// Frames drawn with a robot in them, and the poses offered / dropped so far.
  std::int64_t frames_drawn() const;
  std::int64_t poses_offered() const;
  /// Wall time from the first to the last frame drawn [s] (0 before two frames).
  double drawing_span_s() const;
  /// The camera of the last frame drawn: where the mouse (drag, wheel) and R left it.
  ViewCamera camera() const;
  /// The GL renderer string of the window's context.
  std::string gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dofbox

#include "exercise_view.hpp"

#include <chrono>
#include <iostream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/base/real_time_pacer.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/sim_robot/encoder_posed_robot.hpp"
#include "dofbox/sim_robot/robot_view_window.hpp"
#include "dofbox/sim_robot/robot_world.hpp"
#include "exercise_video.hpp"

namespace dofbox {

ExerciseView::ExerciseView(const std::string& name, const std::filesystem::path& screenshot, double pace_speed,
                           std::ostream& out)
    : screenshot_(screenshot) {
  try {
    ViewOptions options;
    options.title = name;
    options.screenshot = screenshot;
    options.screenshot_after_frames = 0;  // at the end of the run
    window_ = std::make_unique<RobotViewWindow>(options);
    if (pace_speed > 0.0) pacer_ = std::make_unique<RealTimePacer>(pace_speed);
    fmt::print(out, "view: window open ({}); left drag orbits, wheel zooms, R resets, Q closes it{}\n",
               window_->gl_renderer(),
               pacer_ ? fmt::format("; simulated time shown at {:g} x real time", pace_speed) : std::string());
  } catch (const ViewUnavailable& e) {
    fmt::print(out, "view: no window, {}; the exercise goes on without it\n", e.what());
  }
}

ExerciseView::~ExerciseView() {
  if (!closed_) close(std::cout);
}

bool ExerciseView::is_open() const { return window_ && window_->is_open(); }

void ExerciseView::offer(const RobotWorld& world, double time_s, const RobotWorld* ghost) {
  if (window_) window_->offer(world, time_s, ghost);
}

void ExerciseView::pace(double simulated_s) {
  if (paced()) pacer_->hold(simulated_s);
}

bool ExerciseView::paced() const { return pacer_ && is_open(); }

std::int64_t ExerciseView::frames_drawn() const { return window_ ? window_->frames_drawn() : 0; }

bool ExerciseView::wait_until_drawn(std::int64_t frames, double max_wait_s) const {
  if (!window_) return false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_wait_s);
  while (window_->is_open() && window_->frames_drawn() <= frames && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return window_->frames_drawn() > frames;
}

void ExerciseView::annotate(const std::string& key, const std::string& text) {
  if (window_) window_->annotate(key, text);
}

void ExerciseView::wait_until_closed() {
  if (window_) window_->wait_until_closed();
}

void ExerciseView::close(std::ostream& out) noexcept {
  if (closed_) return;
  closed_ = true;
  if (!window_) return;
  try {
    window_->close();
    const double span = window_->drawing_span_s();
    const std::int64_t frames = window_->frames_drawn();
    fmt::print(out, "view: {} frames drawn of {} poses offered ({:.1f} frames/s){}{}\n", frames,
               window_->poses_offered(), span > 0.0 ? static_cast<double>(frames - 1) / span : 0.0,
               pacer_ ? fmt::format("; physics held back {:.1f} s", pacer_->held_s()) : std::string(),
               screenshot_.empty() ? "" : fmt::format("; screenshot {}", screenshot_.string()));
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
  }
  window_.reset();
}

BenchPoses::BenchPoses(const RobotDescription& robot, ExerciseView* view, bool keep_for_video)
    : robot_(robot), view_(view), keep_(keep_for_video) {
  if (view_ != nullptr) {
    live_ = std::make_unique<EncoderPosedRobot>(robot_);
    view_->annotate("pose", kEncoderPoseNote);
    view_->annotate("ghost", "the commanded pose");
  }
  notes_.push_back({0, "pose", kEncoderPoseNote});
}

BenchPoses::~BenchPoses() = default;

void BenchPoses::offer_pose(const JointPoseSample& sample) {
  const std::size_t n = robot_.modules.size();
  if (sample.measured_rad.size() != n) return;  // not this robot's cycle
  if (live_ && view_->is_open()) {
    const RobotWorld& measured = live_->pose(sample.measured_rad);
    const bool ghost = sample.commanded_rad.size() == n;
    view_->offer(measured, sample.time_s, ghost ? &live_->pose_commanded(sample.commanded_rad) : nullptr);
  }
  if (keep_) samples_.push_back({sample.time_s, {sample.measured_rad.begin(), sample.measured_rad.end()}});
}

void BenchPoses::annotate(const std::string& key, const std::string& text) {
  if (view_ != nullptr) view_->annotate(key, text);
  notes_.push_back({samples_.size(), key, text});
}

std::size_t BenchPoses::replay(ExerciseVideo& video) {
  // A robot of its own: the odometry walks the kept cycles from the first again.
  EncoderPosedRobot robot(robot_);
  std::size_t note = 0;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    for (; note < notes_.size() && notes_[note].before_sample <= i; ++note) {
      video.annotate(notes_[note].key, notes_[note].text);
    }
    video.offer(robot.pose(samples_[i].measured_rad), samples_[i].time_s);
  }
  replayed_moved_m_ = robot.moved_m();
  replayed_com_moved_m_ = robot.centre_of_mass_moved_m();
  return samples_.size();
}

}  // namespace dofbox

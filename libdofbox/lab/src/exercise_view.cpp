#include "exercise_view.hpp"

#include <iostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/module/module_parameters.hpp"
#include "dofbox/sim_robot/robot_floor_rest.hpp"
#include "dofbox/sim_robot/robot_view_window.hpp"
#include "dofbox/sim_robot/robot_world.hpp"
#include "exercise_video.hpp"

namespace dofbox {

ExerciseView::ExerciseView(const std::string& name, const std::filesystem::path& screenshot, std::ostream& out)
    : screenshot_(screenshot) {
  try {
    ViewOptions options;
    options.title = name;
    options.screenshot = screenshot;
    options.screenshot_after_frames = 0;  // at the end of the run
    window_ = std::make_unique<RobotViewWindow>(options);
    fmt::print(out, "view: window open ({}); left drag orbits, wheel zooms, R resets, Q closes it\n",
               window_->gl_renderer());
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
    fmt::print(out, "view: {} frames drawn of {} poses offered ({:.1f} frames/s){}\n", frames,
               window_->poses_offered(), span > 0.0 ? static_cast<double>(frames - 1) / span : 0.0,
               screenshot_.empty() ? "" : fmt::format("; screenshot {}", screenshot_.string()));
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
  }
  window_.reset();
}

BenchPoses::BenchPoses(const RobotDescription& robot, ExerciseView* view, bool keep_for_video)
    : measured_(std::make_unique<RobotWorld>(robot, nominal_module_parameters())),
      commanded_(std::make_unique<RobotWorld>(robot, nominal_module_parameters())),
      view_(view),
      keep_(keep_for_video) {
  if (view_ != nullptr) view_->annotate("pose", kBenchPoseNote);
  if (view_ != nullptr) view_->annotate("ghost", "the commanded pose");
  notes_.push_back({0, "pose", kBenchPoseNote});
}

BenchPoses::~BenchPoses() = default;

void BenchPoses::offer_pose(const JointPoseSample& sample) {
  const std::size_t n = measured_->joint_count();
  if (sample.measured_rad.size() != n) return;  // not this robot's cycle
  if (view_ != nullptr && view_->is_open()) {
    angles_.assign(sample.measured_rad.begin(), sample.measured_rad.end());
    measured_->set_joint_angles_rad(angles_);
    rest_on_floor(*measured_);
    const bool ghost = sample.commanded_rad.size() == n;
    if (ghost) {
      angles_.assign(sample.commanded_rad.begin(), sample.commanded_rad.end());
      commanded_->set_joint_angles_rad(angles_);
      rest_on_floor(*commanded_);
    }
    view_->offer(*measured_, sample.time_s, ghost ? commanded_.get() : nullptr);
  }
  if (keep_) samples_.push_back({sample.time_s, {sample.measured_rad.begin(), sample.measured_rad.end()}});
}

void BenchPoses::annotate(const std::string& key, const std::string& text) {
  if (view_ != nullptr) view_->annotate(key, text);
  notes_.push_back({samples_.size(), key, text});
}

std::size_t BenchPoses::replay(ExerciseVideo& video) {
  std::size_t note = 0;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    for (; note < notes_.size() && notes_[note].before_sample <= i; ++note) {
      video.annotate(notes_[note].key, notes_[note].text);
    }
    measured_->set_joint_angles_rad(samples_[i].measured_rad);
    rest_on_floor(*measured_);
    video.offer(*measured_, samples_[i].time_s);
  }
  return samples_.size();
}

}  // namespace dofbox

#include "exercise_video.hpp"

#include <unistd.h>

#include <iostream>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/sim_robot/robot_bench.hpp"
#include "dofbox/sim_robot/robot_video.hpp"
#include "dofbox/sim_robot/robot_world.hpp"
#include "exercise_view.hpp"

namespace dofbox {

ExerciseVideo::ExerciseVideo(const std::string& name, std::ostream& out) {
  temporary_ = std::filesystem::temp_directory_path() / fmt::format("dofbox-{}-{}.mp4", name, ::getpid());
  try {
    VideoOptions options;
    options.title = name;
    video_ = std::make_unique<RobotVideo>(temporary_, options);
    status_ = "video.mp4";
  } catch (const RenderUnavailable& e) {
    status_ = fmt::format("skipped: {}", e.what());
    fmt::print(out, "video: skipped, no video can be made here ({}); every other result is written\n", e.what());
  }
}

std::string write_robot_photos(const std::string& mjcf, const std::filesystem::path& figures_directory,
                               std::ostream& out) {
  try {
    std::filesystem::create_directories(figures_directory);
    for (PhotoView view : {PhotoView::iso, PhotoView::side, PhotoView::top}) {
      write_png(figures_directory / fmt::format("photo_{}.png", photo_view_name(view)), photograph_mjcf(mjcf, view));
    }
    fmt::print(out, "photos: {}/photo_iso.png, photo_side.png, photo_top.png (1280 x 720)\n",
               figures_directory.string());
    return "figures/photo_*.png";
  } catch (const RenderUnavailable& e) {
    fmt::print(out, "photos: skipped, no picture can be rendered here ({}); every other result is written\n",
               e.what());
    return fmt::format("skipped: {}", e.what());
  }
}

std::unique_ptr<ExerciseVideo> open_exercise_video(const std::string& name, bool no_video, std::ostream& out) {
  if (no_video) return std::make_unique<ExerciseVideo>("--no-video");
  return std::make_unique<ExerciseVideo>(name, out);
}

ExerciseVideo::ExerciseVideo(std::string reason) : status_("skipped: " + std::move(reason)) {}

ExerciseVideo::~ExerciseVideo() {
  if (!finished_) finish(nullptr, std::cout);
}

void ExerciseVideo::attach(RobotBench& bench, ExerciseView* view) {
  RobotVideo* v = video_.get();
  if (v == nullptr && view == nullptr) return;
  bench_ = &bench;
  bench.set_step_observer([v, view](const RobotWorld& w, double t) {
    if (v != nullptr) v->offer(w, t);
    if (view != nullptr) {
      view->offer(w, t);
      view->pace(t);  // --view-speed: the physics waits for the wall clock here
    }
  });
}

void ExerciseVideo::film(RobotWorld& world, ExerciseView* view) {
  RobotVideo* v = video_.get();
  if (v == nullptr && view == nullptr) return;
  const double last = v != nullptr ? v->last_frame_time_s() : -1.0;
  const double offset = (last < 0 || v == nullptr ? 0.0 : last + 1.0 / v->options().fps) - world.time_s();
  world.set_step_observer([v, view, offset](const RobotWorld& w) {
    if (v != nullptr) v->offer(w, w.time_s() + offset);
    if (view != nullptr) {
      view->offer(w, w.time_s() + offset);
      view->pace(w.time_s() + offset);
    }
  });
}

void ExerciseVideo::offer(const RobotWorld& world, double time_s) {
  if (video_) video_->offer(world, time_s);
}

void ExerciseVideo::annotate(const std::string& key, const std::string& text) {
  if (video_) video_->annotate(key, text);
}

void ExerciseVideo::finish(const std::filesystem::path* folder, std::ostream& out) noexcept {
  if (finished_) return;
  finished_ = true;
  if (!video_) return;
  try {
    if (bench_ != nullptr) bench_->set_step_observer({});
    const std::filesystem::path sheet = folder != nullptr ? *folder / "figures" / "frames.png" : std::filesystem::path{};
    if (folder != nullptr) std::filesystem::create_directories(*folder / "figures");
    const RobotVideo::Result r = video_->finish(sheet);
    const int fps = video_->options().fps;
    video_.reset();
    if (folder == nullptr || r.frames == 0) {
      std::filesystem::remove(temporary_);
      return;
    }
    const std::filesystem::path target = *folder / "video.mp4";
    std::error_code ec;
    std::filesystem::rename(temporary_, target, ec);
    if (ec) {  // another file system: copy, then remove
      std::filesystem::copy_file(temporary_, target, std::filesystem::copy_options::overwrite_existing);
      std::filesystem::remove(temporary_);
    }
    fmt::print(out, "video: {} ({} frames, {:.1f} s at {} frames/s) and figures/frames.png\n", target.string(),
               r.frames, r.duration_s, fps);
  } catch (const std::exception& e) {
    std::cerr << "video: not written: " << e.what() << "\n";
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
    video_.reset();
  }
}

}  // namespace dofbox

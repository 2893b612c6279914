#pragma once
// The video of a robot exercise's simulated run (private to lab; exercise.hpp names
// only the calls): ExerciseVideo owns the RobotVideo (sim_robot/robot_video.hpp),
// attaches it to the simulated robot or to a world an exercise films, and at the end
// moves video.mp4 and figures/frames.png into the result folder.
//
// status(): what summary.json records as the parameter "video": "video.mp4" when a
// video is being recorded, else "skipped: <why>" (--no-video, no EGL, no ffmpeg, a
// real bench with --no-video). At a real bench the video is made after the run from
// the encoder readings the exercise kept (BenchPoses in exercise_view.hpp, fed to offer()).
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

namespace dofbox {

class RobotBench;
class RobotWorld;
class RobotVideo;
class ExerciseView;

class ExerciseVideo {
 public:
  /// A recorder for exercise `name` (temporary file until finish()), or, when a video
  /// cannot be made, a skipped one with the reason (printed once on `out`).
  ExerciseVideo(const std::string& name, std::ostream& out);
  /// A video that is skipped for `reason` (nothing printed).
  explicit ExerciseVideo(std::string reason);
  ~ExerciseVideo();

  bool recording() const { return video_ != nullptr; }
  const std::string& status() const { return status_; }

  /// Frames from every physics step of the bench's world; the live view (may be null)
  /// is shown every step too.
  void attach(RobotBench& bench, ExerciseView* view = nullptr);
  /// Frames from every step of `world` (its own time continued after the last frame),
  /// and the live view (may be null).
  void film(RobotWorld& world, ExerciseView* view = nullptr);
  /// One pose of a world at `time_s` (a robot posed from encoder readings).
  void offer(const RobotWorld& world, double time_s);
  void annotate(const std::string& key, const std::string& text);

  /// Stops recording; with a result folder, moves the video to <folder>/video.mp4 and
  /// writes <folder>/figures/frames.png, printing one line; without, deletes it. Any
  /// failure is printed as one line on stderr (never thrown). Idempotent.
  void finish(const std::filesystem::path* folder, std::ostream& out) noexcept;

 private:
  std::string status_;
  std::filesystem::path temporary_;
  std::unique_ptr<RobotVideo> video_;
  RobotBench* bench_{nullptr};
  bool finished_{false};
};

/// ex07's photos: figures_directory/photo_{iso,side,top}.png (1280 x 720) of `mjcf`.
/// Returns "figures/photo_*.png" or "skipped: <why>" (printed as one line), never throws
/// for missing graphics.
std::string write_robot_photos(const std::string& mjcf, const std::filesystem::path& figures_directory,
                               std::ostream& out);

/// The video of a robot exercise: recording unless `no_video` (frames come from
/// attach(), film() or, at a real bench, offer()), else skipped with the reason.
std::unique_ptr<ExerciseVideo> open_exercise_video(const std::string& name, bool no_video, std::ostream& out);

}  // namespace dofbox

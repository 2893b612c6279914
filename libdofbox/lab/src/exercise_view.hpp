#pragma once
// The live view of a robot exercise (--view, issue 11; private to lab like
// exercise_video.hpp): ExerciseView owns the RobotViewWindow (sim_robot), and, at a
// real bench, BenchPoses turns the joint angles of every bus cycle (a PoseSink, see
// dofbox/lab/pose_sink.hpp) into the robot description's pose for the window and
// records them for the video made from encoder readings.
//
// The base of a real robot is not measured: BenchPoses keeps it level where the robot
// stands in its model (its start), moved up or down to rest on the floor
// (sim_robot/robot_floor_rest.hpp), and the overlay says so.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "dofbox/lab/pose_sink.hpp"
#include "dofbox/robot/robot_description.hpp"

namespace dofbox {

class RobotViewWindow;
class RobotWorld;
class ExerciseVideo;

class ExerciseView {
 public:
  /// Opens the window titled `name`, or prints one line why none can be opened (then
  /// is_open() is false and every call does nothing). `screenshot`: a PNG of the last
  /// frame when the view closes (empty: none).
  ExerciseView(const std::string& name, const std::filesystem::path& screenshot, std::ostream& out);
  ~ExerciseView();
  ExerciseView(const ExerciseView&) = delete;
  ExerciseView& operator=(const ExerciseView&) = delete;

  bool is_open() const;
  void offer(const RobotWorld& world, double time_s, const RobotWorld* ghost = nullptr);
  void annotate(const std::string& key, const std::string& text);
  /// Blocks until the person closes the window (ex07: the design stays on screen).
  void wait_until_closed();
  /// Closes the window, printing one line (frames drawn, the screenshot); never throws.
  void close(std::ostream& out) noexcept;

 private:
  std::unique_ptr<RobotViewWindow> window_;
  std::filesystem::path screenshot_;
  bool closed_{false};
};

/// The overlay line of a pose from a real bench.
inline constexpr const char* kBenchPoseNote = "from encoder readings; base level, kept where it started, resting on the floor";

/// A real bench: every bus cycle's joint angles pose the robot description (measured,
/// and the commanded pose as a ghost) for the view, and are kept for the video.
class BenchPoses final : public PoseSink {
 public:
  /// `view` may be null (no window); `keep_for_video`: keep every cycle's angles.
  BenchPoses(const RobotDescription& robot, ExerciseView* view, bool keep_for_video);
  ~BenchPoses() override;

  void offer_pose(const JointPoseSample& sample) override;
  /// The overlay line `key` from the next cycle on (the view now, the video when replayed).
  void annotate(const std::string& key, const std::string& text);

  std::size_t cycles() const { return samples_.size(); }
  /// Replays the kept cycles into `video` (frames every 1/fps of bench time). Returns
  /// the number of cycles given.
  std::size_t replay(ExerciseVideo& video);

 private:
  struct Sample {
    double time_s;
    std::vector<double> measured_rad;
  };
  struct Note {
    std::size_t before_sample;
    std::string key;
    std::string text;
  };
  std::unique_ptr<RobotWorld> measured_;
  std::unique_ptr<RobotWorld> commanded_;
  ExerciseView* view_;
  bool keep_;
  std::vector<Sample> samples_;
  std::vector<Note> notes_;
  std::vector<double> angles_;
};

}  // namespace dofbox

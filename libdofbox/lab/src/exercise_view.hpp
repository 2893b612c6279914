#pragma once
// The live view of a robot exercise (--view, issue 11; private to lab like
// exercise_video.hpp): ExerciseView owns the RobotViewWindow (sim_robot), and, at a
// real bench, BenchPoses turns the joint angles of every bus cycle (a PoseSink, see
// dofbox/lab/pose_sink.hpp) into the robot description's pose for the window (its base
// placed by contact odometry) and records them for the video made from encoder readings.
//
// Pacing: a simulated run steps its physics much faster than real time; with a speed
// (--view-speed, 1 = real time) the simulated robot's step observer calls pace() after
// offer(), which holds the physics back to wall time x speed (base/real_time_pacer.hpp).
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
class RealTimePacer;
class EncoderPosedRobot;

class ExerciseView {
 public:
  /// Opens the window titled `name`, or prints one line why none can be opened (then
  /// is_open() is false and every call does nothing). `screenshot`: a PNG of the last
  /// frame when the view closes (empty: none). `pace_speed`: simulated seconds shown per
  /// wall second by pace() (0: pace() does nothing; a real bench runs in real time anyway).
  ExerciseView(const std::string& name, const std::filesystem::path& screenshot, double pace_speed,
               std::ostream& out);
  ~ExerciseView();
  ExerciseView(const ExerciseView&) = delete;
  ExerciseView& operator=(const ExerciseView&) = delete;

  bool is_open() const;
  void offer(const RobotWorld& world, double time_s, const RobotWorld* ghost = nullptr);
  /// Simulated physics at `simulated_s`: waits until that time is due at the pace speed,
  /// while the window is open (closed by the person: the run goes on unpaced).
  void pace(double simulated_s);
  /// Whether pace() holds the physics back (a pace speed, and the window open).
  bool paced() const;
  /// Frames the window has drawn (0 without a window).
  std::int64_t frames_drawn() const;
  /// Waits, at most `max_wait_s`, until the window has drawn more than `frames` frames
  /// (or closed). The first frame of a model builds its GL context, which on a software
  /// rasteriser under load takes seconds: a paced run waits for it rather than play its
  /// first seconds to a window that draws nothing. Returns whether it drew.
  bool wait_until_drawn(std::int64_t frames, double max_wait_s) const;
  void annotate(const std::string& key, const std::string& text);
  /// Blocks until the person closes the window (ex07: the design stays on screen).
  void wait_until_closed();
  /// Closes the window, printing one line (frames drawn, the screenshot); never throws.
  void close(std::ostream& out) noexcept;

 private:
  std::unique_ptr<RobotViewWindow> window_;
  std::unique_ptr<RealTimePacer> pacer_;
  std::filesystem::path screenshot_;
  bool closed_{false};
};

/// A real bench: every bus cycle's joint angles pose the robot description (measured,
/// and the commanded pose as a ghost; the base placed by contact odometry,
/// sim_robot/encoder_posed_robot.hpp) for the view, and are kept for the video.
class BenchPoses final : public PoseSink {
 public:
  /// `view` may be null (no window); `keep_for_video`: keep every cycle's angles.
  BenchPoses(const RobotDescription& robot, ExerciseView* view, bool keep_for_video);
  ~BenchPoses() override;

  void offer_pose(const JointPoseSample& sample) override;
  /// The overlay line `key` from the next cycle on (the view now, the video when replayed).
  void annotate(const std::string& key, const std::string& text);

  std::size_t cycles() const { return samples_.size(); }
  /// Replays the kept cycles into `video` (frames every 1/fps of bench time), the
  /// odometry started again from the first. Returns the number of cycles given.
  std::size_t replay(ExerciseVideo& video);
  /// How far the replayed robot's base and its centre of mass moved along x by contact
  /// odometry [m] (0 before replay()).
  double replayed_moved_m() const { return replayed_moved_m_; }
  double replayed_centre_of_mass_moved_m() const { return replayed_com_moved_m_; }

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
  RobotDescription robot_;
  std::unique_ptr<EncoderPosedRobot> live_;  // the view's (null without a view)
  ExerciseView* view_;
  bool keep_;
  std::vector<Sample> samples_;
  std::vector<Note> notes_;
  double replayed_moved_m_{};
  double replayed_com_moved_m_{};
};

}  // namespace dofbox

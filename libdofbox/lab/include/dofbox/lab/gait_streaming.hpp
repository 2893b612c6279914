#pragma once
// The one road of the robot's joint commands (handout 5.5.1.4, exercises 9-11): a gait
// streamed to every joint over the bus, cycle after cycle. Each cycle writes every
// joint's position setpoint and reads every joint's encoder position in one batch
// (ModuleBus::cycle: codec -> transport -> serial port -> translator -> module), so a
// run on the simulated robot (RobotBench behind a pseudo-terminal) takes exactly the
// road of a run at the bench. Time is the bench's clock: the wall clock at a bench,
// simulated time (advanced by the wire time of every cycle) on the simulated robot.
//
// A run is a plan of segments: forwards or backwards for a duration (the gait's own
// clock advances with the bench's clock), or stop (the setpoints held, positions still
// read). The gait's amplitude is blended in from zero over blend_in_s of gait time, so
// the robot does not jump at its first cycle. Ctrl-C is checked every cycle
// (check_interrupt() throws Interrupted; the caller turns the motors off).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dofbox/base/clock.hpp"
#include "dofbox/bus/module_bus.hpp"
#include "dofbox/bus/module_commands.hpp"
#include "dofbox/lab/pose_sink.hpp"
#include "dofbox/robot/robot_gait.hpp"

namespace dofbox {

enum class GaitCommand { forwards, backwards, stop };

/// "forward", "backward" or "stop".
std::string_view gait_command_name(GaitCommand command);

struct GaitSegment {
  GaitCommand command{GaitCommand::stop};
  double duration_s{};
};

/// Parses a plan "forward:2,stop:0.5,backward:3": forward / backward counts are gait
/// periods (`period_s` each), stop counts are seconds. Throws Error naming the item
/// ("gait plan item 'sideways:1': unknown 'sideways' (forward, backward, stop)") on an
/// unknown command, a missing ':' or a count that is not a finite number >= 0.
std::vector<GaitSegment> parse_gait_plan(std::string_view plan, double period_s);

struct GaitStreamingOptions {
  PidGains gains{kRobotJointGains};
  std::int64_t pwm_limit{kFullPwmLimit};
  double blend_in_s{-1.0};          ///< amplitude ramp [s of gait time]; < 0: one gait period
  double min_cycle_period_s{0.0};   ///< 0: as fast as the bus allows; else cycles are paced
};

/// What one cycle did, given to the per-cycle callback after the cycle's transactions.
struct GaitCycle {
  std::size_t index{};              ///< cycles since the streamer was made
  std::size_t segment{};            ///< index in the plan being run
  GaitCommand command{};
  double time_s{};                  ///< bench clock at the cycle's start
  double end_time_s{};              ///< bench clock after its transactions
  double gait_time_s{};             ///< the gait's own clock at this cycle
  double blend{};                   ///< amplitude factor, 0 .. 1
  std::span<const double> setpoints_rad;  ///< in force (written this cycle unless stop)
  std::span<const double> positions_rad;  ///< encoder positions read this cycle
};
/// Return false to end the run after this cycle.
using GaitCycleCallback = std::function<bool(const GaitCycle&)>;

struct GaitSegmentReport {
  GaitSegment segment;
  double start_s{};
  double end_s{};
  std::size_t cycles{};
  double cycle_rate_Hz{};
  bool ended_early{false};          ///< the callback ended the run
};

class GaitStreamer {
 public:
  /// `bus`, `clock` and `gait` must outlive the streamer; `joints` are the I2C
  /// addresses in gait order (joint i follows the gait's angle i). Throws RangeError
  /// when the gait's joint count differs from joints.size().
  GaitStreamer(ModuleBus& bus, Clock& clock, std::vector<std::uint8_t> joints, const Gait& gait,
               GaitStreamingOptions options = {});

  /// Takes every joint into position control at 0 rad with the streaming gains and
  /// pwm limit (enter_position_mode_all) and restarts the gait (restart()).
  void program_joints();
  /// The gait's clock back to 0: the next motion blends in again from the zero pose.
  void restart();

  /// Streams one segment; `on_cycle` (may be empty) sees every cycle.
  GaitSegmentReport run(const GaitSegment& segment, const GaitCycleCallback& on_cycle = {});
  /// Streams a plan; `on_segment` (may be empty) sees each segment's report as it ends.
  /// Stops early (remaining segments skipped) when on_cycle returns false.
  std::vector<GaitSegmentReport> run(std::span<const GaitSegment> plan, const GaitCycleCallback& on_cycle = {},
                                     const std::function<void(const GaitSegmentReport&)>& on_segment = {});

  double gait_time_s() const { return gait_time_s_; }
  std::size_t cycles() const { return cycles_; }
  double blend_in_s() const { return blend_in_s_; }
  const std::vector<std::uint8_t>& joints() const { return joints_; }
  const Gait& gait() const { return gait_; }
  /// The setpoints last written [rad] (zeros before the first cycle).
  const std::vector<double>& setpoints_rad() const { return setpoints_; }
  /// The positions last read [rad] (zeros before the first cycle).
  const std::vector<double>& positions_rad() const { return positions_; }
  /// Told each segment's command ("forward", "stop", "backward") as it starts; e.g.
  /// Exercise::annotator(), the video's overlay (issue 11).
  void set_command_observer(std::function<void(std::string_view)> observer) { command_observer_ = std::move(observer); }
  /// Given every cycle's positions read and setpoints in force (may be null: none);
  /// e.g. Exercise::pose_sink(), the live view and video of a real bench (issue 11).
  void set_pose_sink(PoseSink* sink) { pose_sink_ = sink; }

 private:
  GaitSegmentReport run_segment(const GaitSegment& segment, std::size_t index, const GaitCycleCallback& on_cycle,
                                bool& keep_going);

  ModuleBus& bus_;
  Clock& clock_;
  std::vector<std::uint8_t> joints_;
  const Gait& gait_;
  GaitStreamingOptions options_;
  std::function<void(std::string_view)> command_observer_;
  PoseSink* pose_sink_{nullptr};
  double blend_in_s_{};
  const RegisterInfo* setpoint_reg_{};
  const RegisterInfo* position_reg_{};
  double gait_time_s_{0.0};
  std::size_t cycles_{0};
  std::vector<double> setpoints_;
  std::vector<double> positions_;
  std::vector<CycleWrite> writes_;
  std::vector<CycleRead> reads_;
};

}  // namespace dofbox

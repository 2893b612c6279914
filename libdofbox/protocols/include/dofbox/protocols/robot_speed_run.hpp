#pragma once
// Exercise 10 (handout 5.5.2.1): characteristics of the robot.
//   * average speed over >= 50 cm forwards, backwards, and back and forth;
//   * the distance of one movement sequence (one gait period), >= 10 repetitions:
//     mean and standard deviation (n - 1, sample_statistics.hpp);
//   * distance against commanded: after N periods, measured against N x mean step;
//   * odometry from the joint angles read over the bus and the robot's own kinematics
//     (robot_kinematics.hpp: every module's box corners), assuming no slip
//     (ContactOdometry), against the true displacement; any robot file.
// The gait always travels the one road (GaitStreamer over the bus). On the simulated
// robot the distances are the true centre of mass (MuJoCo) along the walking direction
// - the robot's heading when the run's counted periods start (robot_geometry.hpp) - and
// each run also reports the heading change and the lateral drift (+ to the robot's
// left) at its end; before each of the
// three runs the robot is put back at its start (RobotBench::restart, as a student
// puts it back on the tape); each run starts with one period of blend-in, not counted.
// At a bench the student types the distances and times measured with a tape and a
// stopwatch (BenchOperator::ask_number).
//
// At a bench the student also reads the sideways offset from the tape and the turn.
//
// Plausibility (summary.json "checks", docs/results.md): the robot advanced in the
// commanded direction (forwards > 0, backwards < 0, the mean step > 0); the repetitions'
// sd is at most kStepSdFractionMax of the mean; each run's heading changed by at most
// kHeadingChangeMax_deg.
//
// data.csv (simulated robot): run (0 forwards, 1 backwards, 2 back and forth), time
// since the run's first counted period, periods (a row with the whole number at the
// end of every period), true x (along the walking direction) and odometry x relative to
// the run's start, true y (lateral, + to the robot's left), heading change [rad].
//
// data.csv at a bench: one row per measurement, written before the next question, so
// that a run ended early keeps every reading typed so far: run 3 (kBenchRepetitionsRun)
// one row per repetition (time on the bench's clock since the first, periods 1..N, true
// x the tape's distances summed); runs 0 and 1 the speed runs (time the stopwatch's,
// periods, true x the distance, true y the sideways offset, heading change the turn);
// run 2 back and forth (time, periods out and back, true x the distance from the start
// at the end). odometry x is empty (NaN) at a bench. Every typed value also goes into
// summary.json's results as it is typed (round_trip_path, round_trip_time included).
#include <vector>

#include "dofbox/lab/exercise.hpp"
#include "dofbox/results/plausibility.hpp"

namespace dofbox {

/// Repetitions whose sd exceeds this fraction of their mean are not one gait's step.
inline constexpr double kStepSdFractionMax = 0.25;
/// data.csv's `run` of the repetitions at a bench (0, 1, 2: the speed runs).
inline constexpr double kBenchRepetitionsRun = 3;
/// A run that turns the robot by more than this is not "moving over one dimension".
inline constexpr double kHeadingChangeMax_deg = 5.0;

struct RobotSpeedProtocol {
  int repetitions{10};       ///< movement sequences (gait periods) measured, >= 10
  double distance_m{0.5};    ///< length of the speed runs, >= 0.5 (quick: at most 0.2)
};

struct RobotSpeedResult {
  std::vector<double> repetition_distances_m;
  double step_mean_m{};
  double step_sd_m{};        ///< n - 1; NaN for fewer than 2 repetitions
  std::vector<double> distance_measured_m;   ///< after 1, 2, ... periods
  std::vector<double> distance_commanded_m;  ///< N x step mean
  double forward_speed_m_per_s{}, forward_distance_m{}, forward_time_s{};
  double backward_speed_m_per_s{}, backward_distance_m{}, backward_time_s{};
  double round_trip_speed_m_per_s{}, round_trip_return_m{};
  double forward_lateral_drift_m{}, forward_heading_change_deg{};    ///< at the run's end
  double backward_lateral_drift_m{}, backward_heading_change_deg{};  ///< at the run's end
  double odometry_displacement_m{};  ///< NaN at a bench
  double true_displacement_m{};      ///< NaN at a bench
};

/// Length of the speed runs the protocol asks for [m]: max(distance, 0.5), or
/// min(distance, 0.2) when quick.
double robot_speed_target_m(const RobotSpeedProtocol& protocol, bool quick);

/// The plausibility checks of a result (header comment) into `plausibility`.
void check_robot_speed(const RobotSpeedResult& result, Plausibility& plausibility);

/// The whole exercise on `exercise` (ExerciseBench::robot): prints, writes data.csv and
/// summary.json (status complete, plausibility checks).
RobotSpeedResult run_robot_speed(Exercise& exercise, const RobotSpeedProtocol& protocol);

}  // namespace dofbox

#pragma once
// Exercise 9 (handout 5.5.1.4): control the robot over the bus - forwards, backwards,
// stop. The gait is streamed to every module through the one gait-streaming loop
// (dofbox/lab/gait_streaming.hpp), at a bench or on the simulated robot alike. A plan
// ("forward:2,stop:0.5,backward:2") runs unattended; without one, keys typed on `keys`
// (f, b, s, q + Enter) each run one period forwards, one backwards, 0.5 s stopped, or
// quit. With --yes and no plan a default demonstration runs (the lab's regeneration).
//
// data.csv and summary.json: GaitRunLog (dofbox/lab/gait_run_log.hpp), the same record
// a program of one's own writes (dofbox/lab/gait_run_record.hpp).
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "dofbox/lab/exercise.hpp"
#include "dofbox/lab/gait_run_log.hpp"
#include "dofbox/lab/gait_streaming.hpp"
#include "dofbox/results/plausibility.hpp"

namespace dofbox {

/// The plan run with --yes and no --run.
inline constexpr const char* kDefaultGaitDemonstration = "forward:3,stop:0.5,backward:3";

/// The simulated robot's true centre-of-mass x [m] (MuJoCo); NaN at a bench.
double robot_true_x_m(Exercise& exercise);

struct GaitControlRun {
  std::vector<GaitSegmentReport> segments;
  std::size_t bus_cycles{};
  double displacement_m{};  ///< true, simulated robot only (NaN at a bench)
  /// Centre-of-mass x at the end of each segment since the start [m] (NaN at a bench).
  std::vector<double> segment_end_displacement_m;
};

/// check_gait_directions() of the run (lab/gait_run_log.hpp).
void check_gait_control(const GaitControlRun& run, Plausibility& plausibility);

/// The whole exercise on `exercise` (ExerciseBench::robot): programs the joints,
/// runs `plan` (or the keys), writes data.csv and summary.json (status complete).
/// Throws Error for a bad plan before anything moves.
GaitControlRun run_gait_control(Exercise& exercise, std::string plan, std::istream& keys);

}  // namespace dofbox

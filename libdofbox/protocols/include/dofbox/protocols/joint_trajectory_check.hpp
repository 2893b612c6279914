#pragma once
// Exercise 8 (handout 5.5.1.3): a trajectory in joint space. The gait is a set of
// keyframes (data/gaits/*.toml) interpolated with a periodic cubic (robot_gait.hpp);
// the check holds it against the module's limits and records the movement sequence
// forwards and backwards:
//   * angles within +/- 90 deg (handout 3.2.1);
//   * commanded joint speeds below the no-load output speed U_supply / (k_M r);
//   * torques within the module's rating (data/module.toml mechanics.max_torque_Nm,
//     handout 3.2.1 "~1 Nm") less the margin a gait must keep (mechanics.torque_margin:
//     the limit is (1 - margin) x rating), by their MAXIMUM, not a percentile: the measured shaft
//     torque of every module drive, evaluated at every physics step, and the torque the
//     planned trajectory needs (below). Every exceedance of the measured torque is
//     reported (joint, direction, start and end time, peak); the joints run with
//     kFullPwmLimit, as the robot programs do (module/torque_rating.hpp: why);
//   * independent inverse dynamics: the torque each joint needs to follow the PLANNED
//     trajectory (angles, speeds and accelerations of the gait's spline, the base and
//     the floor contacts as simulated at that instant; PlannedInverseDynamics in
//     sim_robot/robot_dynamics.hpp) set beside the measured shaft torque: rms
//     difference and correlation over all joints and samples;
// played on the simulated robot in-process (play_gait_with_modules: every joint a full
// simulated module, the setpoint written every tick - the bus is not the subject here),
// recording the commanded and reached angles, both torques and the module positions for
// the figures (scripts/plot_ex08.py). Plausibility (check_joint_trajectory): the result
// is "suspect" when an angle, a speed or a torque is beyond its limit, or the two
// torques disagree.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dofbox/lab/exercise.hpp"
#include "dofbox/results/plausibility.hpp"
#include "dofbox/robot/robot_gait.hpp"

namespace dofbox {

/// The planned trajectory alone, sampled every 1 ms over one period.
struct PlannedTrajectoryLimits {
  double max_angle_rad{};
  double max_speed_rad_per_s{};
};
PlannedTrajectoryLimits planned_trajectory_limits(const Gait& gait);

/// Where a torque peaked.
struct TorquePeak {
  double torque_Nm{};       ///< signed value at the peak (|torque| largest)
  std::size_t joint{};      ///< module index, description order
  std::string joint_name;
  int direction{};          ///< 0 forwards, 1 backwards
  double time_s{};          ///< time since the recording of that direction began
};

/// One interval during which a joint's measured shaft torque exceeded the rating.
struct TorqueExceedance {
  std::string joint_name;
  int direction{};
  double start_s{};
  double end_s{};
  double peak_Nm{};         ///< signed value at the largest |torque| of the interval
};

/// Agreement the planned (inverse-dynamics) and measured torques must reach: the
/// correlation of the two over all joints and samples, and their rms difference
/// relative to the rms of the measured torque.
inline constexpr double kMinTorqueCorrelation = 0.6;
inline constexpr double kMaxRelativeRmsTorqueDifference = 0.8;

struct JointTrajectoryCheck {
  PlannedTrajectoryLimits planned;
  double range_rad{};
  double speed_limit_rad_per_s{};
  double torque_rating_Nm{};
  double required_torque_margin{};  ///< fraction of the rating a gait must stay below it
  std::int64_t pwm_limit{};
  TorquePeak max_shaft;     ///< measured, every physics step
  TorquePeak max_planned;   ///< inverse dynamics of the plan, every tick
  std::vector<TorqueExceedance> exceedances;
  double over_rating_fraction{};   ///< of (joint, physics step) samples with |shaft torque| > rating
  double rms_shaft_torque_Nm{};
  double rms_torque_difference_Nm{};  ///< planned - measured, every tick, all joints
  double torque_correlation{};
  double max_tracking_error_rad{};
  double displacement_forwards_m{};
  double displacement_backwards_m{};
  bool angles_ok{false};
  bool speeds_ok{false};
  bool torques_ok{false};   ///< both maxima within the rating less the required margin
  /// The largest torque a gait may reach: (1 - required_torque_margin) x torque_rating_Nm.
  double torque_limit_Nm() const { return (1.0 - required_torque_margin) * torque_rating_Nm; }
  bool torques_agree{false};
};

/// The verdicts of `check` (angles_ok ... torques_agree) from its values, and the
/// plausibility checks of exercise 8 into `p`: max angle, max speed, max measured and
/// max planned torque within their limits, planned-vs-measured agreement.
void check_joint_trajectory(JointTrajectoryCheck& check, Plausibility& p);

/// The whole exercise on `exercise` (ExerciseBench::robot_model): prints the check,
/// writes data.csv and summary.json (status complete; "suspect" when a check fails).
JointTrajectoryCheck run_joint_trajectory_check(Exercise& exercise);

}  // namespace dofbox

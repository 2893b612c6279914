#pragma once
// Exercise 11 (handout 5.5.3.1): the heaviest load the robot can push. A box (payload,
// convex mesh, robot_mjcf.hpp) rests on the floor just in front of the robot's head;
// the robot walks forwards for one blend-in gait period plus `periods` whole periods,
// the gait streamed over the bus (GaitStreamer, the road of a bench run).
//
// Criterion (issue 10): a payload counts as MOVED when it is pushed steadily: its mean
// speed over the whole gait periods after the blend-in one is at least min_speed_m_s
// (default 5 mm/s: about a quarter of the inchworm's free walking speed, 18 mm/s).
// With contacts that obey Coulomb (robot_mjcf.hpp) a payload either slides with the
// robot or stays; creep no longer counts. Masses are tried in order until one is not
// moved, then bisected between the last moved and the first not moved; the resolution
// is the width of that last bracket.
//
// Two bounds predicted from the robot's data before any trial (not fitted to it):
//   traction: the mean push cannot exceed the robot's own floor friction, and the
//     payload slides only when the push exceeds its floor friction:
//       mu_payload m g <= mu_floor m_robot g   =>   m <= m_robot mu_floor / mu_payload
//   torque rating at the pushing lever (virtual work): over one period the joints do at
//     most tau_rating * (sum of every joint's angle travelled per period, from the
//     gait's plan) of work; pushing the payload v T forwards against its friction takes
//     mu_payload m g v T. At the criterion's speed v_min the pushing lever is
//     v_min T / travel [m/rad] and
//       m <= tau_rating travel / (mu_payload g v_min T).
// The smaller one binds. Plausibility (results/plausibility.hpp): suspect when the
// maximum exceeds the binding bound by more than the resolution, the sweep is not
// monotone, or the robot did not advance (check_max_mass()).
//
// On the simulated robot each trial is a fixture action (RobotBench::restart: the robot
// back at its start, the payload of that mass in front of its head); positions and the
// robot-on-payload contact force are ground truth. At a bench the student places each
// mass and types the distance it was pushed (the speed is that distance over the whole
// walk).
#include <functional>
#include <string>
#include <vector>

#include "dofbox/lab/exercise.hpp"
#include "dofbox/results/plausibility.hpp"

namespace dofbox {

struct MaxMassProtocol {
  double min_speed_m_s{0.005};     ///< mean payload speed over whole periods that counts as moved
  double payload_friction{0.6};    ///< sliding friction of the payload (simulation)
  int periods{5};                  ///< whole gait periods measured after the blend-in one
  std::vector<double> sweep_kg;    ///< masses tried in order until one is not moved
  int bisections{5};

  /// The handout run for a gait of period_s: whole periods covering >= 10 s, 10 masses
  /// 0.2 .. 3 kg, 5 bisections; quick: >= 6 s, 5 masses, 3. Throws RangeError for a
  /// period that is not positive.
  static MaxMassProtocol handout(bool quick, double period_s);
};

struct MassTrial {
  double mass_kg{};
  double displacement_m{};         ///< payload advance over the whole periods
  double mean_speed_m_s{};         ///< displacement / (periods T)
  double slowest_period_speed_m_s{};  ///< NaN at a bench
  double robot_displacement_m{};   ///< robot's centre of mass over the same periods; NaN at a bench
  bool moved{false};
  double contact_force_mean_N{};   ///< NaN at a bench
  double contact_force_p95_N{};
  double contact_fraction{};
  double contact_force_z_mean_N{};
};

/// Bisection on a monotone "moved" predicate: tries `sweep` in order until a mass does
/// not move, then bisects `bisections` times between the last moved and the first not
/// moved. Returns every trial in the order made.
std::vector<MassTrial> sweep_masses(const std::vector<double>& sweep, int bisections,
                                    const std::function<MassTrial(double)>& trial);

/// What the bounds are predicted from.
struct MaxMassInputs {
  double robot_mass_kg{};
  double floor_friction{};
  double payload_friction{};
  double torque_rating_Nm{};       ///< data/module.toml
  double joint_travel_rad{};       ///< sum over joints of |dq| over one planned gait period
  double period_s{};
  double min_speed_m_s{};
  int periods{};
};

struct MaxMassBounds {
  double traction_mass_kg{};       ///< m_robot mu_floor / mu_payload
  double pushing_lever_m_per_rad{};  ///< v_min T / joint travel
  double torque_mass_kg{};         ///< tau_rating / lever / (mu_payload g)
  double binding_mass_kg{};        ///< the smaller
  std::string binding;             ///< "traction" or "torque"
};

MaxMassBounds predict_max_mass_bounds(const MaxMassInputs& inputs);

/// Sum over joints of the angle each travels over one period of the planned gait [rad]
/// (sampled finely; the plan, not the simulation).
double gait_joint_travel_rad(const Gait& gait);

struct MaxMassResult {
  std::vector<MassTrial> trials;
  MaxMassBounds bounds;
  double max_mass_kg{};            ///< 0 when even the first mass did not move
  double first_unmoved_mass_kg{};  ///< NaN when every mass moved
  double resolution_kg{};          ///< first_unmoved - max (NaN when either is missing)
  bool monotone{true};             ///< see sweep_is_monotone()
  bool robot_advanced{false};      ///< in the lightest trial, by >= min speed over the periods
  double robot_mass_kg{};
};

/// Monotone sweep: every payload moved is lighter than every payload not moved, and
/// the mean speed never rises with mass by more than `tolerance_m_s` (the criterion's
/// speed: noise below it cannot flip a verdict).
bool sweep_is_monotone(const std::vector<MassTrial>& trials, double tolerance_m_s);

/// The result of a sweep against its predicted bounds.
MaxMassResult evaluate_max_mass(std::vector<MassTrial> trials, const MaxMassInputs& inputs);

/// Adds ex11's plausibility checks: max_mass within the binding bound (+ resolution),
/// sweep_monotone, robot_advanced. Returns false when one failed.
bool check_max_mass(const MaxMassResult& result, Plausibility& plausibility);

/// The whole exercise on `exercise` (ExerciseBench::robot): prints, writes data.csv and
/// summary.json (status complete; "suspect" when a check fails).
MaxMassResult run_max_mass_sweep(Exercise& exercise, const MaxMassProtocol& protocol);

}  // namespace dofbox

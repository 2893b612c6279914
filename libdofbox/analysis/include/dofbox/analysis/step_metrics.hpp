#pragma once
// Figures of merit of one step response (exercises 5 and 6): overshoot, rise time,
// settling time, steady-state error and the first-order bandwidth estimate of the
// handout (5.4.2.2.2: treat the closed loop as a first-order system, tau = the time to
// 63 % of the step, f_b = 1 / (2 pi tau)). Works on any sampled trace, predicted or
// measured, in any unit (the same for samples, initial value and target).
#include <span>

namespace dofbox {

struct StepMetricOptions {
  double settling_band{0.02};      ///< fraction of the step size
  double absolute_band{0.0};       ///< the settling band is at least this wide (e.g. one encoder count)
  double final_window_s{0.05};     ///< the final value is the mean over the last final_window_s
};

struct StepMetrics {
  double initial{};
  double target{};
  double final_value{};            ///< mean over the final window
  double peak{};                   ///< furthest excursion in the step's direction
  double overshoot_pct{};          ///< (peak - target) / step * 100, >= 0
  double rise_time_s{};            ///< 10 % -> 90 % of the response's travel, from its value at the
                                   ///< step to its final value (NaN if it did not move towards the target)
  double time_constant_s{};        ///< step instant -> 63.2 % of the step (NaN if never)
  double bandwidth_Hz{};           ///< 1 / (2 pi time_constant): first-order estimate
  double settling_time_s{};        ///< step instant -> entering the band for good (NaN if never)
  double steady_state_error{};     ///< target - final_value
};

/// Metrics of samples (t, y) of a step from `initial` to `target` applied at t_step_s.
/// Crossings are interpolated linearly between samples. Throws RangeError for fewer
/// than 2 samples, mismatched sizes or target == initial.
StepMetrics step_metrics(std::span<const double> time_s, std::span<const double> y, double t_step_s,
                         double initial, double target, const StepMetricOptions& options = {});

}  // namespace dofbox

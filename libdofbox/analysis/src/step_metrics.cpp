#include "dofbox/analysis/step_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "dofbox/base/errors.hpp"

namespace dofbox {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// First time the normalised response z = (y - initial)/step reaches `level`, after t_step.
double first_crossing(std::span<const double> t, std::span<const double> z, double t_step, double level) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t_step) continue;
    if (z[i] >= level) {
      if (i == 0 || t[i - 1] < t_step || z[i - 1] >= level) return t[i];
      const double f = (level - z[i - 1]) / (z[i] - z[i - 1]);
      return t[i - 1] + f * (t[i] - t[i - 1]);
    }
  }
  return kNaN;
}

}  // namespace

StepMetrics step_metrics(std::span<const double> t, std::span<const double> y, double t_step, double initial,
                         double target, const StepMetricOptions& options) {
  if (t.size() != y.size() || t.size() < 2)
    throw RangeError(fmt::format("step_metrics: need >= 2 samples of time and value (got {} and {})", t.size(), y.size()));
  const double step = target - initial;
  if (step == 0.0) throw RangeError("step_metrics: the step is zero (target == initial)");
  std::vector<double> z(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) z[i] = (y[i] - initial) / step;

  StepMetrics m;
  m.initial = initial;
  m.target = target;
  // Final value: mean over the final window.
  const double t_end = t.back();
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t_end - options.final_window_s && t[i] >= t_step) {
      sum += y[i];
      ++n;
    }
  }
  m.final_value = n > 0 ? sum / static_cast<double>(n) : y.back();
  double z_peak = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_step) z_peak = std::max(z_peak, z[i]);
  m.peak = initial + z_peak * step;
  m.overshoot_pct = std::max(0.0, (z_peak - 1.0) * 100.0);
  // Rise time on the response's own travel, from where it stood when the step came to
  // its final value (the usual definition, as Matlab's stepinfo): a real joint starts
  // and stops within its friction deadband of the setpoints (ex05's 1 count), so 90 % of
  // the commanded travel may never be reached by a response that has plainly risen.
  double y0 = y.front();
  for (std::size_t i = 0; i < t.size() && t[i] <= t_step; ++i) y0 = y[i];
  const double travel = m.final_value - y0;
  if (travel * step > 0.0) {  // moved in the commanded direction
    std::vector<double> zr(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) zr[i] = (y[i] - y0) / travel;
    m.rise_time_s = first_crossing(t, zr, t_step, 0.9) - first_crossing(t, zr, t_step, 0.1);
  } else {
    m.rise_time_s = kNaN;
  }
  const double t63 = first_crossing(t, z, t_step, 1.0 - std::exp(-1.0));
  m.time_constant_s = t63 - t_step;
  m.bandwidth_Hz = 1.0 / (2.0 * std::numbers::pi * m.time_constant_s);
  const double band = std::max(options.settling_band * std::abs(step), options.absolute_band);
  // Settled: the last sample outside the band, then the next sample time.
  std::size_t last_outside = t.size();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t_step) continue;
    if (std::abs(y[i] - target) > band) last_outside = i;
  }
  if (last_outside == t.size()) {
    m.settling_time_s = 0.0;
  } else if (last_outside + 1 < t.size()) {
    m.settling_time_s = t[last_outside + 1] - t_step;
  } else {
    m.settling_time_s = kNaN;
  }
  m.steady_state_error = target - m.final_value;
  return m;
}

}  // namespace dofbox

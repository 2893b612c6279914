#include "dofbox/analysis/step_metrics.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"

using namespace dofbox;

TEST(StepMetrics, FirstOrderResponse) {
  const double T = 0.01;
  std::vector<double> t, y;
  for (int i = 0; i <= 4000; ++i) {
    t.push_back(i * 1e-4);
    y.push_back(2.0 + 3.0 * (1.0 - std::exp(-t.back() / T)));
  }
  const StepMetrics m = step_metrics(t, y, 0.0, 2.0, 5.0);
  EXPECT_NEAR(m.time_constant_s, T, 1e-5);
  EXPECT_NEAR(m.bandwidth_Hz, 1.0 / (2.0 * std::numbers::pi * T), 0.02);
  EXPECT_NEAR(m.rise_time_s, T * std::log(9.0), 1e-5);
  EXPECT_NEAR(m.settling_time_s, T * std::log(50.0), 2e-4);
  EXPECT_NEAR(m.overshoot_pct, 0.0, 1e-12);
  EXPECT_NEAR(m.steady_state_error, 0.0, 1e-6);
}

TEST(StepMetrics, SecondOrderOvershootAndNegativeSteps) {
  const double zeta = 0.5, wn = 100.0;
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  std::vector<double> t, y;
  for (int i = 0; i <= 5000; ++i) {
    const double ti = i * 1e-4;
    t.push_back(ti);
    const double s = 1.0 - std::exp(-zeta * wn * ti) * (std::cos(wd * ti) + zeta * wn / wd * std::sin(wd * ti));
    y.push_back(-s);  // a step from 0 to -1
  }
  const StepMetrics m = step_metrics(t, y, 0.0, 0.0, -1.0);
  EXPECT_NEAR(m.overshoot_pct, 100.0 * std::exp(-zeta * std::numbers::pi / std::sqrt(1 - zeta * zeta)), 0.05);
  EXPECT_THROW(step_metrics(t, y, 0.0, 1.0, 1.0), RangeError);
}

// A joint with a friction deadband starts one count past its old setpoint and stops one
// count short of the new one (ex06's 10-count step, seed 1: -4 -> 4 for -5 -> 5). The rise
// time is taken on the response's own travel, so it is the exponential's T ln 9 (as
// Matlab's stepinfo would say), not "never reached 90 % of the command".
TEST(StepMetrics, RiseTimeOnTheResponsesOwnTravel) {
  const double T = 0.02;
  std::vector<double> t, y;
  for (int i = 0; i <= 4000; ++i) {
    t.push_back(i * 1e-4);
    y.push_back(-4.0 + 8.0 * (1.0 - std::exp(-t.back() / T)));
  }
  const StepMetrics m = step_metrics(t, y, 0.0, -5.0, 5.0);
  EXPECT_NEAR(m.rise_time_s, T * std::log(9.0), 1e-5);
  EXPECT_NEAR(m.steady_state_error, 1.0, 1e-3);  // still measured against the command

  // A response that moved away from the target has no rise time.
  std::vector<double> away(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) away[i] = -4.0 - (y[i] + 4.0);
  EXPECT_TRUE(std::isnan(step_metrics(t, away, 0.0, -5.0, 5.0).rise_time_s));
}

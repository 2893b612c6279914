#include "dofbox/analysis/gait_stride.hpp"

#include <fmt/format.h>

#include "dofbox/analysis/robot_odometry.hpp"
#include "dofbox/base/errors.hpp"

namespace dofbox {

double no_slip_stride_m(const RobotDescription& robot, const Gait& gait, GaitDirection direction,
                        int samples_per_period) {
  if (samples_per_period < 16) {
    throw RangeError(fmt::format("no_slip_stride_m: samples_per_period = {} must be at least 16", samples_per_period));
  }
  RobotOdometry odometry(robot);
  double x_after_first_period_m = 0.0;
  for (int i = 0; i <= 2 * samples_per_period; ++i) {
    const double t_s = gait.period_s * static_cast<double>(i) / samples_per_period;
    const double x_m = odometry.update(gait.angles_rad(t_s, direction));
    if (i == samples_per_period) x_after_first_period_m = x_m;
  }
  return odometry.x_m() - x_after_first_period_m;
}

}  // namespace dofbox

// The no-slip stride of a gait: a kinematic prediction with the properties of one. A
// shape that does not change goes nowhere; the stride does not depend on how fast the
// shapes follow each other; playing the cycle backwards carries the robot back by the
// same stride (no slip: the displacement is a path integral over the cycle of shapes).
#include "dofbox/analysis/gait_stride.hpp"

#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"

using namespace dofbox;

namespace {

const RobotDescription& inchworm() {
  static const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  return robot;
}

}  // namespace

TEST(GaitStride, AShapeThatDoesNotChangeGoesNowhere) {
  Gait still = load_gait(gait_file("inchworm_wave"), inchworm());
  for (GaitKeyframe& k : still.keyframes) k.angles_rad = still.keyframes.front().angles_rad;
  EXPECT_NEAR(no_slip_stride_m(inchworm(), still, GaitDirection::forwards), 0.0, 1e-12);
}

TEST(GaitStride, TheShippedWaveStridesForwardsAndBackByTheSameDistanceAtAnyTempo) {
  Gait wave = load_gait(gait_file("inchworm_wave"), inchworm());
  const double forwards = no_slip_stride_m(inchworm(), wave, GaitDirection::forwards);
  const double backwards = no_slip_stride_m(inchworm(), wave, GaitDirection::backwards);
  EXPECT_GT(forwards, 0.03) << "the wave is made to walk forwards";
  EXPECT_NEAR(backwards, -forwards, 1e-3 * forwards);
  wave.period_s *= 0.5;
  EXPECT_NEAR(no_slip_stride_m(inchworm(), wave, GaitDirection::forwards), forwards, 1e-9);
  // Finer sampling converges: the shapes, not the samples, decide.
  EXPECT_NEAR(no_slip_stride_m(inchworm(), wave, GaitDirection::forwards, 500), forwards, 0.01 * forwards);
}

TEST(GaitStride, RefusesTooFewSamples) {
  const Gait wave = load_gait(gait_file("inchworm_wave"), inchworm());
  EXPECT_THROW(no_slip_stride_m(inchworm(), wave, GaitDirection::forwards, 15), RangeError);
}

#include "dofbox/base/real_time_pacer.hpp"

#include <chrono>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"

using namespace dofbox;
using Wall = std::chrono::steady_clock;

namespace {
double seconds_since(Wall::time_point t) { return std::chrono::duration<double>(Wall::now() - t).count(); }
}  // namespace

TEST(RealTimePacer, RefusesBadSpeedsAndLags) {
  EXPECT_THROW(RealTimePacer(0.0), RangeError);
  EXPECT_THROW(RealTimePacer(-1.0), RangeError);
  EXPECT_THROW(RealTimePacer(std::numeric_limits<double>::infinity()), RangeError);
  EXPECT_THROW(RealTimePacer(std::numeric_limits<double>::quiet_NaN()), RangeError);
  EXPECT_THROW(RealTimePacer(1.0, -0.1), RangeError);
  EXPECT_NO_THROW(RealTimePacer(1.0, 0.0));
}

TEST(RealTimePacer, SimulatedTimeNeverRunsAheadOfWallTimeTimesSpeed) {
  for (const double speed : {1.0, 4.0}) {
    RealTimePacer pacer(speed);
    // 1 ms steps, as the robot's physics takes them (0.95 ms), for 0.2 s of simulated time.
    const Wall::time_point start = Wall::now();
    pacer.hold(0.0);
    for (int k = 1; k <= 200; ++k) {
      const double t = 0.001 * k;
      pacer.hold(t);
      ASSERT_GE(seconds_since(start) * speed, t - 1e-9) << "speed " << speed << ", step " << k;
    }
    const double wall = seconds_since(start);
    EXPECT_GE(wall, 0.2 / speed);
    // Late wake-ups on a loaded machine do not add up (every step is due from the anchor).
    EXPECT_LT(wall, 0.2 / speed + 0.15) << "speed " << speed;
    EXPECT_GT(pacer.held_s(), 0.5 * 0.2 / speed);
    EXPECT_EQ(pacer.anchors(), 1);
  }
}

TEST(RealTimePacer, APauseIsNotMadeUpForAndTimeGoingBackReanchors) {
  RealTimePacer pacer(1.0, 0.05);
  pacer.hold(10.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // nothing stepped meanwhile
  pacer.hold(10.001);  // 0.2 s behind: the anchor moves to now
  EXPECT_EQ(pacer.anchors(), 2);
  const Wall::time_point start = Wall::now();
  pacer.hold(10.101);  // 0.1 s after the new anchor: held, not rushed through
  EXPECT_GE(seconds_since(start), 0.09);
  pacer.hold(3.0);  // a new world starting again at an earlier time
  EXPECT_EQ(pacer.anchors(), 3);
  const Wall::time_point again = Wall::now();
  pacer.hold(3.0);
  EXPECT_LT(seconds_since(again), 0.05) << "at the anchor's own time nothing is due";
}

// Exercise 10's protocol: on the simulated robot (the gait over the bus, distances from
// MuJoCo) the statistics are those of the repetitions (n - 1), forwards goes along the
// walking direction and backwards against it, straight; the plausibility checks trip on
// constructed bad runs; the dog walks 50 cm forwards and backwards.
#include "dofbox/protocols/robot_speed_run.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dofbox/analysis/gait_stride.hpp"
#include "dofbox/base/sample_statistics.hpp"
#include "dofbox/results/plausibility.hpp"
#include "results_test_support.hpp"
#include "robot_exercise_support.hpp"

using namespace dofbox;

TEST(RobotSpeedRun, TargetDistanceIsAtLeastHalfAMetreOrAtMostTwentyCentimetresQuick) {
  RobotSpeedProtocol p;
  p.distance_m = 0.3;
  EXPECT_DOUBLE_EQ(robot_speed_target_m(p, false), 0.5);
  EXPECT_DOUBLE_EQ(robot_speed_target_m(p, true), 0.2);
  p.distance_m = 0.1;
  EXPECT_DOUBLE_EQ(robot_speed_target_m(p, true), 0.1);
}

TEST(RobotSpeedRun, SimulatedRobotWalksBothWaysOverTheBus) {
  test::TempDir dir("ex10");
  auto o = test::open_exercise("ex10_robot_speed", ExerciseBench::robot,
                               {"--quick", "--yes", "--no-video", "--out", dir.path().string()});
  const RobotSpeedResult r = run_robot_speed(*o->exercise, RobotSpeedProtocol{});
  ASSERT_EQ(r.repetition_distances_m.size(), 10u);
  EXPECT_DOUBLE_EQ(r.step_mean_m, sample_mean(r.repetition_distances_m));
  EXPECT_DOUBLE_EQ(r.step_sd_m, sample_standard_deviation(r.repetition_distances_m));
  // The step and the speeds against the gait's no-slip stride (its kinematics and
  // contact sequence, analysis/gait_stride.hpp, no simulation), within 10 %: the
  // modules lag their commands and a stance corner creeps a little, each a few per cent
  // of the stride (docs/results.md, ex10).
  const Gait& gait = o->exercise->gait();
  const double stride_m = no_slip_stride_m(o->exercise->robot(), gait, GaitDirection::forwards);
  EXPECT_NEAR(r.step_mean_m, stride_m, 0.10 * stride_m);
  EXPECT_NEAR(r.forward_speed_m_per_s, stride_m / gait.period_s, 0.10 * stride_m / gait.period_s);
  EXPECT_NEAR(r.backward_speed_m_per_s, -stride_m / gait.period_s, 0.10 * stride_m / gait.period_s);
  EXPECT_GE(std::abs(r.backward_distance_m), 0.2);
  EXPECT_GT(r.round_trip_speed_m_per_s, 0.005);
  // Back and forth is run 0 walked back as many periods: it ends near the start (the
  // two directions' speeds differ by ~10 %), at about the speed of either direction.
  EXPECT_LT(std::abs(r.round_trip_return_m), 0.3 * r.forward_distance_m);
  EXPECT_NEAR(r.round_trip_speed_m_per_s, 0.5 * (r.forward_speed_m_per_s - r.backward_speed_m_per_s),
              0.2 * r.forward_speed_m_per_s);
  ASSERT_EQ(r.distance_measured_m.size(), r.distance_commanded_m.size());
  EXPECT_NEAR(r.distance_measured_m.back(), r.true_displacement_m, 1e-9);
  EXPECT_TRUE(std::isfinite(r.odometry_displacement_m));
  // Straight (issue 10): the shipped inchworm keeps its heading within 5 deg.
  EXPECT_LE(std::abs(r.forward_heading_change_deg), kHeadingChangeMax_deg);
  EXPECT_LE(std::abs(r.backward_heading_change_deg), kHeadingChangeMax_deg);
  EXPECT_FALSE(o->exercise->results().plausibility().suspect());
}

TEST(RobotSpeedRun, TheDogWalksHalfAMetreForwardsAndBackwards) {
  // Issue 10: ex10 takes any robot file with its gait; the dog walks >= 50 cm both ways
  // in the commanded direction. Its heading and repeatability are reported, not asserted
  // (seed 1 turns it by ~6 deg over the 1 m forward run, which the heading check flags;
  // with the Coulomb contacts of issue 10 item 3 it turned more and its steps varied).
  // --no-video: the walk is the subject (the video has its own tests); rendering its ~6600
  // frames took 135 of the test's 147 s, 12 s without.
  test::TempDir dir("ex10dog");
  auto o = test::open_exercise("ex10_robot_speed", ExerciseBench::robot,
                               {"--yes", "--no-video", "--robot", robot_file("dog").string(), "--gait",
                                gait_file("dog_walk").string(), "--out", dir.path().string()});
  const RobotSpeedResult r = run_robot_speed(*o->exercise, RobotSpeedProtocol{});
  EXPECT_GE(r.forward_distance_m, 0.5);
  EXPECT_LE(r.backward_distance_m, -0.5);
  EXPECT_GT(r.step_mean_m, 0.0);
  for (const PlausibilityCheck& c : o->exercise->results().plausibility().checks()) {
    if (c.name.rfind("advanced_", 0) == 0) {
      EXPECT_TRUE(c.passed) << c.detail;
    }
  }
}

namespace {

// A plausible run: 10 steps of ~70 mm, +35 mm/s forwards, -36 mm/s backwards, straight.
RobotSpeedResult good_run() {
  RobotSpeedResult r;
  r.repetition_distances_m = {0.070, 0.072, 0.068, 0.071, 0.069, 0.070, 0.073, 0.067, 0.070, 0.070};
  r.step_mean_m = sample_mean(r.repetition_distances_m);
  r.step_sd_m = sample_standard_deviation(r.repetition_distances_m);
  r.forward_distance_m = 0.52;
  r.forward_time_s = 14.9;
  r.forward_speed_m_per_s = r.forward_distance_m / r.forward_time_s;
  r.backward_distance_m = -0.51;
  r.backward_time_s = 14.0;
  r.backward_speed_m_per_s = r.backward_distance_m / r.backward_time_s;
  r.forward_heading_change_deg = 1.5;
  r.backward_heading_change_deg = -2.0;
  return r;
}

std::vector<std::string> failed(const RobotSpeedResult& r) {
  Plausibility p;
  check_robot_speed(r, p);
  std::vector<std::string> out;
  for (const PlausibilityCheck& c : p.checks()) {
    if (!c.passed) out.push_back(c.name);
  }
  return out;
}

}  // namespace

TEST(RobotSpeedRun, APlausibleRunPassesEveryCheck) {
  EXPECT_TRUE(failed(good_run()).empty());
}

TEST(RobotSpeedRun, TheRegeneratedKitsBackwardsCreepingRunIsSuspect) {
  // The run a regenerated kit once reported "ok": forwards -0.8 mm/s, repetitions sd
  // 47 mm on a 48 mm mean.
  RobotSpeedResult r = good_run();
  r.forward_speed_m_per_s = -0.0008;
  r.forward_distance_m = -0.0008 * r.forward_time_s;
  r.step_mean_m = 0.048;
  r.step_sd_m = 0.047;
  EXPECT_EQ(failed(r), (std::vector<std::string>{"advanced_forwards", "step_sd_fraction"}));
}

TEST(RobotSpeedRun, EachCheckTripsOnItsBadRun) {
  RobotSpeedResult r = good_run();
  r.backward_distance_m = 0.01;
  r.backward_speed_m_per_s = 0.0007;
  EXPECT_EQ(failed(r), std::vector<std::string>{"advanced_backwards"});
  r = good_run();
  r.step_mean_m = -0.002;
  EXPECT_EQ(failed(r), (std::vector<std::string>{"step_forwards", "step_sd_fraction"}));
  r = good_run();
  r.step_sd_m = 0.26 * r.step_mean_m;
  EXPECT_EQ(failed(r), std::vector<std::string>{"step_sd_fraction"});
  r.step_sd_m = NAN;  // fewer than two repetitions
  EXPECT_EQ(failed(r), std::vector<std::string>{"step_sd_fraction"});
  r = good_run();
  r.forward_heading_change_deg = 33.0;  // the two-lane inchworm before issue 10
  EXPECT_EQ(failed(r), std::vector<std::string>{"heading_change_forwards"});
  r = good_run();
  r.backward_heading_change_deg = -5.5;
  EXPECT_EQ(failed(r), std::vector<std::string>{"heading_change_backwards"});
}

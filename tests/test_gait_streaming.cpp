// The one gait-streaming loop: plans parsed with their errors, and the gait streamed
// over the bus to the simulated robot behind a pseudo-terminal - the robot walks
// forwards then back, every cycle's setpoints reach the modules' firmware, a stop
// holds them, the callback can end a run, pacing is kept.
#include "dofbox/lab/gait_streaming.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/lab/bench_connection.hpp"
#include "dofbox/sim_robot/robot_bench.hpp"

using namespace dofbox;
using ::testing::HasSubstr;

namespace {

struct SimulatedRobot {
  SimulatedRobot() : bench(options()), robot(load_robot_description(robot_file("inchworm"))),
                     gait(load_gait(gait_file("inchworm_wave"), robot)) {
    for (const RobotModule& m : robot.modules) joints.push_back(static_cast<std::uint8_t>(m.i2c_address));
  }
  static BenchOptions options() {
    BenchOptions o;
    o.robot = robot_file("inchworm").string();
    return o;
  }
  double true_x() {
    double x = NAN;
    bench.robot_bench()->with_world([&](RobotWorld& w, std::vector<ModuleJointDrive*>&) { x = w.centre_of_mass_m().x(); });
    return x;
  }
  std::vector<std::int64_t> firmware_setpoints() {
    std::vector<std::int64_t> out;
    bench.robot_bench()->with_world([&](RobotWorld&, std::vector<ModuleJointDrive*>& m) {
      for (ModuleJointDrive* d : m) out.push_back(d->firmware().read("position_setpoint"));
    });
    return out;
  }
  BenchConnection bench;
  RobotDescription robot;
  Gait gait;
  std::vector<std::uint8_t> joints;
};

}  // namespace

TEST(GaitPlan, ParsesPeriodsAndSeconds) {
  const auto plan = parse_gait_plan("forward:2,stop:0.5,backward:1.5", 2.0);
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[0].command, GaitCommand::forwards);
  EXPECT_DOUBLE_EQ(plan[0].duration_s, 4.0);
  EXPECT_EQ(plan[1].command, GaitCommand::stop);
  EXPECT_DOUBLE_EQ(plan[1].duration_s, 0.5);
  EXPECT_EQ(plan[2].command, GaitCommand::backwards);
  EXPECT_DOUBLE_EQ(plan[2].duration_s, 3.0);
  EXPECT_TRUE(parse_gait_plan("", 2.0).empty());
  EXPECT_EQ(gait_command_name(GaitCommand::backwards), "backward");
}

TEST(GaitPlan, RefusesBadItemsNamingThem) {
  auto message = [](const std::string& plan) {
    try {
      parse_gait_plan(plan, 2.0);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("forward:1,sideways:1"), HasSubstr("item 'sideways:1': unknown 'sideways'"));
  EXPECT_THAT(message("forward"), HasSubstr("item 'forward': expected name:count"));
  EXPECT_THAT(message("forward:two"), HasSubstr("count 'two' is not a number"));
  EXPECT_THAT(message("stop:-1"), HasSubstr("count '-1'"));
  EXPECT_THAT(message("forward:1x"), HasSubstr("count '1x'"));
  EXPECT_THAT(message("forward:1,,stop:1"), HasSubstr("empty item"));
}

TEST(GaitStreamer, RefusesAGaitForAnotherJointCount) {
  SimulatedRobot r;
  std::vector<std::uint8_t> five(r.joints.begin(), r.joints.end() - 1);
  EXPECT_THROW(GaitStreamer(r.bench.bus(), r.bench.clock(), five, r.gait), RangeError);
}

TEST(GaitStreamer, WalksTheSimulatedRobotForwardsThenBackOverTheBus) {
  SimulatedRobot r;
  GaitStreamer streamer(r.bench.bus(), r.bench.clock(), r.joints, r.gait);
  streamer.program_joints();
  const double x0 = r.true_x();
  std::size_t cycles_seen = 0;
  double max_tracking = 0.0;
  const auto plan = parse_gait_plan("forward:3", r.gait.period_s);
  const auto reports = streamer.run(plan, [&](const GaitCycle& c) {
    ++cycles_seen;
    EXPECT_EQ(c.setpoints_rad.size(), 6u);
    EXPECT_GE(c.end_time_s, c.time_s);
    EXPECT_LE(c.blend, 1.0);
    // The positions read over the bus follow the setpoints once blended in.
    if (c.gait_time_s > r.gait.period_s) {
      for (std::size_t j = 0; j < 6; ++j) max_tracking = std::max(max_tracking, std::abs(c.setpoints_rad[j] - c.positions_rad[j]));
    }
    return true;
  });
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(cycles_seen, reports[0].cycles);
  EXPECT_EQ(streamer.cycles(), cycles_seen);
  EXPECT_GT(reports[0].cycle_rate_Hz, 50.0);
  const double three_periods_s = 3 * r.gait.period_s;  // "forward:3" counts periods
  EXPECT_NEAR(reports[0].end_s - reports[0].start_s, three_periods_s, 0.05);
  EXPECT_NEAR(streamer.gait_time_s(), three_periods_s, 0.05);
  EXPECT_LT(max_tracking, 0.35) << "the joints do not follow the streamed setpoints";
  // What the firmware holds is what the last cycle wrote.
  const RegisterInfo* sp = r.bench.bus().map().find("position_setpoint");
  const auto held = r.firmware_setpoints();
  for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(held[j], sp->from_si(streamer.setpoints_rad()[j]));
  const double x1 = r.true_x();
  EXPECT_GT(x1 - x0, 0.08) << "three periods forwards (~78 mm each after the blend-in one, issue 10)";

  // Stop: nothing written, the setpoints held; then backwards brings it back.
  streamer.run({GaitCommand::stop, 0.5});
  EXPECT_EQ(r.firmware_setpoints(), held);
  EXPECT_NEAR(streamer.gait_time_s(), three_periods_s, 0.05) << "the gait's clock stands still while stopped";
  streamer.run({GaitCommand::backwards, 3 * r.gait.period_s});
  EXPECT_LT(r.true_x() - x1, -0.08) << "three periods backwards";
}

TEST(GaitStreamer, TheCallbackEndsARunAndPacingHoldsTheCycleRate) {
  SimulatedRobot r;
  GaitStreamingOptions options;
  options.min_cycle_period_s = 0.02;
  options.blend_in_s = 0.0;
  GaitStreamer streamer(r.bench.bus(), r.bench.clock(), r.joints, r.gait, options);
  streamer.program_joints();
  const std::vector<GaitSegment> plan{{GaitCommand::forwards, 1.0}, {GaitCommand::backwards, 1.0}};
  const auto reports = streamer.run(plan, [](const GaitCycle& c) { return c.index < 9; });
  ASSERT_EQ(reports.size(), 1u) << "the second segment is skipped";
  EXPECT_TRUE(reports[0].ended_early);
  EXPECT_EQ(streamer.cycles(), 10u);
  const auto paced = streamer.run({GaitCommand::forwards, 1.0});
  EXPECT_LE(paced.cycle_rate_Hz, 50.0 + 1.0);
  EXPECT_GE(paced.cycle_rate_Hz, 45.0);
}

// The bench side's pose sink (issue 11): every cycle hands the positions it read and
// the setpoints in force, at the bench's time, exactly what the cycle callback sees.
TEST(GaitStreamer, EveryCycleReachesThePoseSink) {
  struct Kept final : PoseSink {
    std::vector<double> times_s;
    std::vector<std::vector<double>> measured;
    std::vector<std::vector<double>> commanded;
    void offer_pose(const JointPoseSample& s) override {
      times_s.push_back(s.time_s);
      measured.emplace_back(s.measured_rad.begin(), s.measured_rad.end());
      commanded.emplace_back(s.commanded_rad.begin(), s.commanded_rad.end());
    }
  } kept;
  SimulatedRobot r;
  GaitStreamer streamer(r.bench.bus(), r.bench.clock(), r.joints, r.gait);
  streamer.program_joints();
  streamer.set_pose_sink(&kept);
  std::vector<std::vector<double>> positions;
  std::vector<std::vector<double>> setpoints;
  std::vector<double> ends_s;
  streamer.run({GaitCommand::forwards, r.gait.period_s}, [&](const GaitCycle& c) {
    positions.emplace_back(c.positions_rad.begin(), c.positions_rad.end());
    setpoints.emplace_back(c.setpoints_rad.begin(), c.setpoints_rad.end());
    ends_s.push_back(c.end_time_s);
    return true;
  });
  ASSERT_EQ(kept.measured.size(), streamer.cycles());
  ASSERT_GT(kept.measured.size(), 10u);
  EXPECT_EQ(kept.measured, positions);
  EXPECT_EQ(kept.commanded, setpoints);
  EXPECT_EQ(kept.times_s, ends_s);
  // The robot moved: the last cycle's measured angles are not the zero pose.
  double largest = 0.0;
  for (double a : kept.measured.back()) largest = std::max(largest, std::abs(a));
  EXPECT_GT(largest, 0.05);
}

// Exercise 9's protocol on the simulated robot: a plan walks it forwards then back,
// keys do the same one period at a time, and a bad plan is refused before anything
// moves.
#include "dofbox/protocols/gait_control.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "results_test_support.hpp"
#include "robot_exercise_support.hpp"

using namespace dofbox;
using ::testing::HasSubstr;

TEST(GaitControl, PlanWalksForwardsThenBackAndRecordsEachSegment) {
  test::TempDir dir("ex09");
  auto o = test::open_exercise("ex09_gait_control", ExerciseBench::robot, {"--yes", "--no-video", "--out", dir.path().string()});
  std::istringstream keys;
  const GaitControlRun forward = run_gait_control(*o->exercise, "forward:2", keys);
  EXPECT_GT(forward.displacement_m, 0.01);  // the straight wave crawls ~19 mm per period (issue 10)
  ASSERT_EQ(forward.segments.size(), 1u);
  EXPECT_GT(forward.bus_cycles, 300u);
  EXPECT_THAT(o->out.str(), HasSubstr("forward 2: "));
  // Logged at 50 Hz of bench time, not once per segment: displacement grows to the end.
  const auto lines = test::read_lines(o->exercise->folder().csv_path());
  const double duration_s = forward.segments[0].end_s - forward.segments[0].start_s;
  EXPECT_GE(lines.size(), static_cast<std::size_t>(20.0 * duration_s)) << "rows at >= 20 Hz";
  EXPECT_EQ(lines.front(), "time_s,command,segment,displacement_m,speed_m_per_s,cycle_rate_Hz");
  const auto last = test::split(lines.back(), ',');
  ASSERT_EQ(last.size(), 6u);
  EXPECT_NEAR(std::stod(last[3]), forward.displacement_m, 0.01);
}

TEST(GaitControl, KeysRunOnePeriodEachAndDefaultDemonstrationWithYes) {
  test::TempDir dir("ex09k");
  auto o = test::open_exercise("ex09_gait_control", ExerciseBench::robot, {"--no-video", "--out", dir.path().string()});
  std::istringstream keys("f\nf\ns\nx\nq\nf\n");
  const GaitControlRun run = run_gait_control(*o->exercise, "", keys);
  ASSERT_EQ(run.segments.size(), 3u) << "f, f, s; unknown keys ignored, nothing after q";
  EXPECT_EQ(run.segments[2].segment.command, GaitCommand::stop);
  EXPECT_GT(run.displacement_m, 0.01);

  test::TempDir dir2("ex09y");
  auto y = test::open_exercise("ex09_gait_control", ExerciseBench::robot, {"--yes", "--no-video", "--out", dir2.path().string()});
  std::istringstream none;
  const GaitControlRun demo = run_gait_control(*y->exercise, "", none);
  EXPECT_EQ(demo.segments.size(), 3u);
  EXPECT_THAT(y->out.str(), HasSubstr(std::string("running ") + kDefaultGaitDemonstration));
}

TEST(GaitControl, BadPlanIsRefusedBeforeResultsOpen) {
  test::TempDir dir("ex09b");
  auto o = test::open_exercise("ex09_gait_control", ExerciseBench::robot, {"--yes", "--no-video", "--out", dir.path().string()});
  std::istringstream keys;
  EXPECT_THROW(run_gait_control(*o->exercise, "forward:1,sideways:1", keys), Error);
  EXPECT_FALSE(o->exercise->has_results());
}

TEST(GaitControl, AdvancingAgainstTheCommandIsSuspect) {
  // Constructed runs (issue 10): forward 3 periods, stop, backward 3 periods.
  auto run_with = [](std::vector<double> ends) {
    GaitControlRun run;
    for (GaitCommand c : {GaitCommand::forwards, GaitCommand::stop, GaitCommand::backwards}) {
      GaitSegmentReport s;
      s.segment = {c, c == GaitCommand::stop ? 0.5 : 6.0};
      run.segments.push_back(s);
    }
    run.segment_end_displacement_m = std::move(ends);
    return run;
  };
  auto failed = [](const GaitControlRun& run) {
    Plausibility p;
    check_gait_control(run, p);
    std::vector<std::string> out;
    for (const PlausibilityCheck& c : p.checks()) {
      if (!c.passed) out.push_back(c.name);
    }
    return std::pair{p.size(), out};
  };
  EXPECT_EQ(failed(run_with({0.20, 0.21, 0.02})), (std::pair{std::size_t{2}, std::vector<std::string>{}}));
  EXPECT_EQ(failed(run_with({-0.01, -0.01, -0.2})).second, std::vector<std::string>{"advanced_forwards"});
  EXPECT_EQ(failed(run_with({0.20, 0.20, 0.25})).second, std::vector<std::string>{"advanced_backwards"});
  EXPECT_EQ(failed(run_with({NAN, NAN, NAN})).first, 0u) << "at a bench nothing is checked";
}

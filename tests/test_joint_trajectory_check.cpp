// Exercise 8's check: the planned limits of the shipped wave against the hand formula
// (30 deg amplitude, peak speed 2 pi A / T); a quick run of the shipped gait within the
// torque rating by its maximum, with the planned and measured torques agreeing; a gait
// built here with a larger amplitude failing the rating; and each plausibility check
// tripping on a constructed bad run.
#include "dofbox/protocols/joint_trajectory_check.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dofbox/sim_robot/robot_renderer.hpp"
#include "results_test_support.hpp"
#include "robot_exercise_support.hpp"

using namespace dofbox;

namespace {

// A travelling sine wave for the inchworm as a gait file: q_k = A sin(2 pi (phase - k/6)).
std::string wave_gait_toml(const std::string& name, double amplitude_deg, double period_s) {
  std::string s = "[gait]\nname = \"" + name + "\"\nrobot = \"inchworm\"\nperiod_s = " + std::to_string(period_s) +
                  "\ninterpolation = \"cubic\"\n";
  for (int i = 0; i < 12; ++i) {
    const double phase = i / 12.0;
    s += "\n[[keyframe]]\nphase = " + std::to_string(phase) + "\n[keyframe.angles_deg]\n";
    for (int k = 0; k < 6; ++k) {
      const double a = amplitude_deg * std::sin(2 * M_PI * (phase - k / 6.0));
      s += "m" + std::to_string(k + 1) + " = " + std::to_string(a) + "\n";
    }
  }
  return s;
}

nlohmann::json summary_of(const std::filesystem::path& root) {
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (e.path().filename() == "summary.json") return nlohmann::json::parse(test::read_text(e.path()));
  }
  throw Error("no summary.json under " + root.string());
}

// A run that passes every check (values as a quick run of the shipped gait makes them).
JointTrajectoryCheck good_run() {
  JointTrajectoryCheck c;
  c.planned = {30 * M_PI / 180, 1.65};
  c.range_rad = M_PI / 2;
  c.speed_limit_rad_per_s = 3.2;
  c.torque_rating_Nm = 1.0;
  c.required_torque_margin = 0.15;  // data/module.toml: the limit is 0.85 N m
  c.max_shaft = {0.7, 2, "m3", 0, 1.2};
  c.max_planned = {-0.6, 3, "m4", 1, 0.4};
  c.rms_shaft_torque_Nm = 0.25;
  c.rms_torque_difference_Nm = 0.1;
  c.torque_correlation = 0.9;
  return c;
}

bool failed(const Plausibility& p, const std::string& name) {
  for (const auto& c : p.checks())
    if (c.name == name) return !c.passed;
  ADD_FAILURE() << "no check " << name;
  return false;
}

}  // namespace

TEST(JointTrajectoryCheck, PlannedLimitsOfAWaveMatchTheHandFormula) {
  test::TempDir dir("ex08_plan");
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  const std::filesystem::path file = dir.path() / "wave.toml";
  std::ofstream(file) << wave_gait_toml("wave", 30.0, 2.0);
  const Gait gait = load_gait(file, robot);
  const PlannedTrajectoryLimits l = planned_trajectory_limits(gait);
  const double A = 30.0 * M_PI / 180.0;
  EXPECT_NEAR(l.max_angle_rad, A, 0.02 * A) << "cubic through keyframes of a 30 deg sine";
  EXPECT_NEAR(l.max_speed_rad_per_s, 2 * M_PI * A / gait.period_s, 0.05 * 2 * M_PI * A / gait.period_s);
}

TEST(JointTrajectoryCheck, QuickRunOfTheShippedGaitReportsEveryExceedanceByTheMaximum) {
  test::TempDir dir("ex08");
  auto o = test::open_exercise("ex08_joint_trajectory", ExerciseBench::robot_model,
                               {"--quick", "--yes", "--no-video", "--out", dir.path().string()});
  const JointTrajectoryCheck c = run_joint_trajectory_check(*o->exercise);
  const std::string printed = o->out.str();
  EXPECT_TRUE(c.angles_ok);
  EXPECT_GT(c.displacement_forwards_m, 0.005);
  EXPECT_LT(c.displacement_backwards_m, -0.002);
  EXPECT_GT(std::abs(c.max_shaft.torque_Nm), 0.1);
  // The verdict is the maximum: any exceedance makes it fail, and each is listed.
  const bool over = std::abs(c.max_shaft.torque_Nm) > c.torque_rating_Nm;
  EXPECT_EQ(over, !c.exceedances.empty());
  for (const TorqueExceedance& e : c.exceedances) {
    EXPECT_GT(std::abs(e.peak_Nm), c.torque_rating_Nm);
    EXPECT_LE(e.start_s, e.end_s);
    EXPECT_NE(printed.find(fmt::format("  {} {}: t = {:.4f}", e.joint_name, e.direction == 0 ? "forwards" : "backwards",
                                       e.start_s)),
              std::string::npos);
  }
  // The shipped gait is made within the rating less its margin: no exceedance at all.
  EXPECT_FALSE(over) << printed;
  EXPECT_TRUE(c.exceedances.empty()) << printed;
  EXPECT_TRUE(c.torques_ok) << printed;
  // The verdict holds both maxima to the rating less the margin of data/module.toml.
  EXPECT_DOUBLE_EQ(c.required_torque_margin, nominal_module_parameters().mechanics.torque_margin);
  EXPECT_NEAR(c.torque_limit_Nm(), (1 - c.required_torque_margin) * c.torque_rating_Nm, 1e-15);
  EXPECT_EQ(c.torques_ok, std::abs(c.max_shaft.torque_Nm) <= c.torque_limit_Nm() &&
                              std::abs(c.max_planned.torque_Nm) <= c.torque_limit_Nm());
  // The independent inverse dynamics of the plan agrees with the measured torque.
  EXPECT_TRUE(c.torques_agree) << printed;
  EXPECT_GT(c.torque_correlation, 0.7);
  const nlohmann::json s = summary_of(dir.path());
  const bool all = c.angles_ok && c.speeds_ok && c.torques_ok && c.torques_agree;
  EXPECT_EQ(s["status"], all ? "ok" : "suspect") << s.dump(1);
  EXPECT_EQ(s["results"]["max_shaft_torque"]["value"].get<double>(), std::abs(c.max_shaft.torque_Nm));
  EXPECT_EQ(s["results"]["torque_exceedances"]["value"].get<double>(), static_cast<double>(c.exceedances.size()));
  EXPECT_EQ(s["results"]["torque_limit"]["value"].get<double>(), c.torque_limit_Nm());
  // The movement sequence as film strips, also with --no-video: nine tiles in 3 x 3.
  for (const char* direction : {"forwards", "backwards"}) {
    const auto strip = dir.path() / "ex08_joint_trajectory" / "figures" / fmt::format("film_strip_{}.png", direction);
    ASSERT_TRUE(std::filesystem::exists(strip)) << printed;
    const RgbImage img = read_png(strip);
    EXPECT_EQ(img.width, 3 * 640 + 4 * 4);
    EXPECT_EQ(img.height, 3 * 300 + 4 * 4);
    EXPECT_GT(image_statistics(img).sd, 10.0);
  }
}

TEST(JointTrajectoryCheck, AGaitBeyondTheRatingFailsAndNamesTheJointAndTime) {
  test::TempDir dir("ex08_strong");
  const std::filesystem::path gait = dir.path() / "strong_wave.toml";
  std::ofstream(gait) << wave_gait_toml("strong_wave", 60.0, 1.6);
  auto o = test::open_exercise("ex08_joint_trajectory", ExerciseBench::robot_model,
                               {"--quick", "--yes", "--no-video", "--gait", gait.string(), "--out", (dir.path() / "out").string()});
  const JointTrajectoryCheck c = run_joint_trajectory_check(*o->exercise);
  EXPECT_FALSE(c.torques_ok) << o->out.str();
  EXPECT_GT(std::abs(c.max_planned.torque_Nm), c.torque_rating_Nm) << "the plan itself needs more than the rating";
  const nlohmann::json s = summary_of(dir.path() / "out");
  EXPECT_EQ(s["status"], "suspect");
  bool named = false;
  for (const auto& r : s["suspect_reasons"]) {
    const std::string reason = r.get<std::string>();
    named = named || (reason.find("at m") != std::string::npos && reason.find("t = ") != std::string::npos);
  }
  EXPECT_TRUE(named) << s["suspect_reasons"].dump();
}

TEST(JointTrajectoryCheck, EachPlausibilityCheckTripsOnAConstructedBadRun) {
  {
    JointTrajectoryCheck c = good_run();
    Plausibility p;
    check_joint_trajectory(c, p);
    EXPECT_FALSE(p.suspect()) << p.reasons().front();
    EXPECT_EQ(p.size(), 5u);
    EXPECT_TRUE(c.angles_ok && c.speeds_ok && c.torques_ok && c.torques_agree);
  }
  auto trip = [](auto spoil, const std::string& name) {
    JointTrajectoryCheck c = good_run();
    spoil(c);
    Plausibility p;
    check_joint_trajectory(c, p);
    EXPECT_TRUE(failed(p, name)) << name;
    EXPECT_EQ(p.reasons().size(), 1u) << name << ": only that check fails";
  };
  trip([](JointTrajectoryCheck& c) { c.planned.max_angle_rad = 100 * M_PI / 180; }, "max_angle");
  trip([](JointTrajectoryCheck& c) { c.planned.max_speed_rad_per_s = 4.0; }, "max_command_speed");
  trip([](JointTrajectoryCheck& c) {
    c.max_shaft.torque_Nm = -1.3;  // a single peak beyond the rating is enough
    c.exceedances.push_back({"m3", 0, 1.2, 1.21, -1.3});
  }, "max_shaft_torque");
  trip([](JointTrajectoryCheck& c) { c.max_planned.torque_Nm = 1.05; }, "max_planned_torque");
  // Within the rating but inside the required margin: the gait is not within its limit.
  trip([](JointTrajectoryCheck& c) { c.max_shaft.torque_Nm = 0.9; }, "max_shaft_torque");
  trip([](JointTrajectoryCheck& c) { c.max_planned.torque_Nm = -0.86; }, "max_planned_torque");
  trip([](JointTrajectoryCheck& c) { c.torque_correlation = 0.2; }, "planned_vs_measured_torque");
  trip([](JointTrajectoryCheck& c) { c.rms_torque_difference_Nm = 0.5; }, "planned_vs_measured_torque");
  trip([](JointTrajectoryCheck& c) { c.torque_correlation = NAN; }, "planned_vs_measured_torque");
}

// Exercise 11's sweep: the bisection on a constructed payload (moves below 1.3 kg), the
// predicted bounds (traction, torque rating at the pushing lever), each plausibility
// check tripping on a constructed bad run, and a quick run on the simulated robot with
// the gait streamed over the bus: monotone, within its binding bound.
#include "dofbox/protocols/max_mass_sweep.hpp"

#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/module/module_load.hpp"
#include "dofbox/results/summary_json.hpp"
#include "results_test_support.hpp"
#include "robot_exercise_support.hpp"

using namespace dofbox;

namespace {

MaxMassInputs inputs() {
  MaxMassInputs in;
  in.robot_mass_kg = 1.11;
  in.floor_friction = 0.6;
  in.payload_friction = 0.6;
  in.torque_rating_Nm = 1.0;
  in.joint_travel_rad = 12.0;
  in.period_s = 2.0;
  in.min_speed_m_s = 0.005;
  in.periods = 5;
  return in;
}

// A payload that moves (at 40 mm/s, slower as it gets heavier) below `limit` kg.
MassTrial constructed(double mass, double limit = 1.0) {
  MassTrial t;
  t.mass_kg = mass;
  t.moved = mass < limit;
  t.mean_speed_m_s = t.moved ? 0.04 - 0.01 * mass : 0.001;
  t.displacement_m = t.mean_speed_m_s * 10.0;
  t.robot_displacement_m = 0.3;
  return t;
}

}  // namespace

TEST(MaxMassSweep, SweepThenBisectionBracketsTheLimit) {
  const auto trials = sweep_masses({0.5, 1.0, 2.0, 3.0}, 4, [](double m) { return constructed(m, 1.3); });
  // 0.5, 1.0 moved, 2.0 not; then 1.5 (no), 1.25 (yes), 1.375 (no), 1.3125 (no).
  ASSERT_EQ(trials.size(), 7u);
  EXPECT_DOUBLE_EQ(trials[2].mass_kg, 2.0);
  EXPECT_DOUBLE_EQ(trials[3].mass_kg, 1.5);
  EXPECT_DOUBLE_EQ(trials[6].mass_kg, 1.3125);
  const MaxMassResult r = evaluate_max_mass(trials, inputs());
  EXPECT_DOUBLE_EQ(r.max_mass_kg, 1.25);
  EXPECT_DOUBLE_EQ(r.first_unmoved_mass_kg, 1.3125);
  EXPECT_DOUBLE_EQ(r.resolution_kg, 0.0625);
  EXPECT_TRUE(r.monotone);
  EXPECT_TRUE(r.robot_advanced);
}

TEST(MaxMassSweep, BoundsArePredictedFromTheRobotsData) {
  const MaxMassBounds b = predict_max_mass_bounds(inputs());
  EXPECT_NEAR(b.traction_mass_kg, 1.11, 1e-12) << "m_robot mu_floor / mu_payload";
  EXPECT_NEAR(b.pushing_lever_m_per_rad, 0.005 * 2.0 / 12.0, 1e-15);
  EXPECT_NEAR(b.torque_mass_kg, 1.0 * 12.0 / (0.6 * kGravity_m_s2 * 0.01), 1e-9);
  EXPECT_EQ(b.binding, "traction");
  EXPECT_DOUBLE_EQ(b.binding_mass_kg, b.traction_mass_kg);
  MaxMassInputs weak = inputs();
  weak.torque_rating_Nm = 0.001;  // a module rated 1 mN m: the torque binds
  const MaxMassBounds w = predict_max_mass_bounds(weak);
  EXPECT_EQ(w.binding, "torque");
  EXPECT_DOUBLE_EQ(w.binding_mass_kg, w.torque_mass_kg);
  EXPECT_LT(w.torque_mass_kg, w.traction_mass_kg);
}

TEST(MaxMassSweep, JointTravelOfTheShippedGaitIsTwiceItsSwingPerJoint) {
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  const Gait gait = load_gait(gait_file("inchworm_wave"), robot);
  // Each joint of the travelling wave swings once per period from its trough to its
  // crest and back: 2 (max - min).
  double expected = 0;
  for (std::size_t j = 0; j < robot.modules.size(); ++j) {
    double lo = 0, hi = 0;
    for (const GaitKeyframe& k : gait.keyframes) {
      lo = std::min(lo, k.angles_rad[j]);
      hi = std::max(hi, k.angles_rad[j]);
    }
    expected += 2 * (hi - lo);
  }
  EXPECT_NEAR(gait_joint_travel_rad(gait), expected, 0.03 * expected);
}

TEST(MaxMassSweep, ChecksPassOnAGoodRun) {
  const MaxMassResult r =
      evaluate_max_mass(sweep_masses({0.2, 0.4, 0.6, 0.8, 1.0, 1.3}, 3, [](double m) { return constructed(m); }),
                        inputs());
  Plausibility p;
  EXPECT_TRUE(check_max_mass(r, p));
  EXPECT_EQ(p.size(), 3u);
  EXPECT_FALSE(p.suspect());
}

TEST(MaxMassSweep, MaximumAboveTheBindingBoundIsSuspect) {
  // Moves up to 2 kg although the robot's traction allows 1.11 kg (the old creeping contacts).
  const MaxMassResult r = evaluate_max_mass(
      sweep_masses({0.5, 1.0, 2.0, 2.5}, 3, [](double m) { return constructed(m, 2.2); }), inputs());
  ASSERT_GT(r.max_mass_kg, r.bounds.binding_mass_kg + r.resolution_kg);
  Plausibility p;
  EXPECT_FALSE(check_max_mass(r, p));
  ASSERT_EQ(p.reasons().size(), 1u);
  EXPECT_NE(p.reasons()[0].find("max_mass"), std::string::npos) << p.reasons()[0];
  EXPECT_NE(p.reasons()[0].find("traction"), std::string::npos) << p.reasons()[0];
}

TEST(MaxMassSweep, WithinTheResolutionAboveTheBoundIsNotSuspect) {
  std::vector<MassTrial> trials{constructed(1.0, 2.0), constructed(1.2, 1.2), constructed(1.12, 1.15)};
  // max 1.12 kg moved, 1.2 not: 10 g over the 1.11 kg bound, resolution 80 g.
  const MaxMassResult r = evaluate_max_mass(trials, inputs());
  EXPECT_DOUBLE_EQ(r.max_mass_kg, 1.12);
  Plausibility p;
  EXPECT_TRUE(check_max_mass(r, p)) << (p.reasons().empty() ? "" : p.reasons()[0]);
}

TEST(MaxMassSweep, NonMonotoneSweepIsSuspect) {
  // 0.6 kg not moved but 0.8 kg moved: the bisection's premise fails.
  std::vector<MassTrial> trials{constructed(0.4), constructed(0.6, 0.5), constructed(0.8), constructed(1.2)};
  MaxMassResult r = evaluate_max_mass(trials, inputs());
  EXPECT_FALSE(r.monotone);
  Plausibility p;
  EXPECT_FALSE(check_max_mass(r, p));
  ASSERT_EQ(p.reasons().size(), 1u);
  EXPECT_NE(p.reasons()[0].find("not monotone"), std::string::npos) << p.reasons()[0];
  // All moved, but a heavier payload much faster than a lighter one: not monotone either.
  std::vector<MassTrial> faster{constructed(0.4), constructed(0.8)};
  faster[1].mean_speed_m_s = faster[0].mean_speed_m_s + 0.02;
  EXPECT_FALSE(sweep_is_monotone(faster, 0.005));
  faster[1].mean_speed_m_s = faster[0].mean_speed_m_s + 0.004;  // within the criterion's speed
  EXPECT_TRUE(sweep_is_monotone(faster, 0.005));
}

TEST(MaxMassSweep, RobotThatDidNotAdvanceIsSuspect) {
  // The payload "moved" (knocked forwards) but the robot itself stayed put.
  std::vector<MassTrial> trials = sweep_masses({0.2, 0.4, 0.6, 0.8, 1.0, 1.3}, 2, [](double m) {
    MassTrial t = constructed(m);
    t.robot_displacement_m = 0.001;
    return t;
  });
  const MaxMassResult r = evaluate_max_mass(trials, inputs());
  EXPECT_FALSE(r.robot_advanced);
  Plausibility p;
  EXPECT_FALSE(check_max_mass(r, p));
  ASSERT_EQ(p.reasons().size(), 1u);
  EXPECT_NE(p.reasons()[0].find("did not advance"), std::string::npos) << p.reasons()[0];
  // Nothing moved at all (no gait): max 0 and the robot did not advance.
  const auto none = sweep_masses({0.2, 0.4}, 3, [](double m) {
    MassTrial t;
    t.mass_kg = m;
    return t;
  });
  ASSERT_EQ(none.size(), 1u) << "stops at the first mass not moved";
  const MaxMassResult rn = evaluate_max_mass(none, inputs());
  EXPECT_EQ(rn.max_mass_kg, 0.0);
  EXPECT_FALSE(rn.robot_advanced);
}

TEST(MaxMassSweep, EverythingMovedHasNoResolution) {
  const auto all = sweep_masses({0.2, 0.4}, 3, [](double m) { return constructed(m, 10.0); });
  ASSERT_EQ(all.size(), 2u) << "no bisection without a mass that did not move";
  const auto r = evaluate_max_mass(all, inputs());
  EXPECT_DOUBLE_EQ(r.max_mass_kg, 0.4);
  EXPECT_TRUE(std::isnan(r.first_unmoved_mass_kg));
  EXPECT_TRUE(std::isnan(r.resolution_kg));
}

// The measured periods cover a duration, whatever the gait's period (a 9 s dog walk
// must not push for 45 s, a 2 s wave not for 4 s only).
TEST(MaxMassSweep, HandoutProtocolCoversTenSecondsOfWholePeriods) {
  EXPECT_EQ(MaxMassProtocol::handout(false, 2.0).periods, 5);
  EXPECT_EQ(MaxMassProtocol::handout(true, 2.0).periods, 3);
  EXPECT_EQ(MaxMassProtocol::handout(false, 4.31).periods, 3);
  EXPECT_EQ(MaxMassProtocol::handout(true, 4.31).periods, 2);
  EXPECT_EQ(MaxMassProtocol::handout(false, 9.0).periods, 2);
  EXPECT_EQ(MaxMassProtocol::handout(true, 12.0).periods, 1);
  EXPECT_THROW(MaxMassProtocol::handout(false, 0.0), RangeError);
  EXPECT_THROW(MaxMassProtocol::handout(false, NAN), RangeError);
}

// The real thing, quick: a light payload is pushed steadily, a heavy one is not, a
// bracket of bisections; the sweep is monotone and the maximum within its binding bound
// plus the resolution (issue 10).
TEST(MaxMassSweep, SimulatedSweepIsMonotoneAndWithinItsBindingBound) {
  test::TempDir dir("ex11");
  auto o = test::open_exercise("ex11_max_mass", ExerciseBench::robot,
                               {"--quick", "--yes", "--no-video", "--out", dir.path().string()});
  MaxMassProtocol p = MaxMassProtocol::handout(true, o->exercise->gait().period_s);
  p.sweep_kg = {0.3, 3.0};
  p.bisections = 3;
  const MaxMassResult r = run_max_mass_sweep(*o->exercise, p);
  ASSERT_EQ(r.trials.size(), 5u) << o->out.str();
  EXPECT_TRUE(r.trials[0].moved) << r.trials[0].mean_speed_m_s;
  EXPECT_GE(r.trials[0].mean_speed_m_s, p.min_speed_m_s);
  EXPECT_GT(r.trials[0].contact_force_mean_N, 0.5) << "the robot pushes it";
  EXPECT_GT(r.trials[0].robot_displacement_m, 0.03) << "and walks";
  EXPECT_FALSE(r.trials[1].moved) << r.trials[1].mean_speed_m_s;
  // The criterion, trial by trial: moved exactly when the mean speed reaches the minimum.
  for (const MassTrial& t : r.trials) {
    EXPECT_EQ(t.moved, t.mean_speed_m_s >= p.min_speed_m_s) << t.mass_kg << " kg: " << t.mean_speed_m_s << " m/s";
  }
  EXPECT_TRUE(r.monotone);
  EXPECT_TRUE(r.robot_advanced);
  EXPECT_EQ(r.bounds.binding, "traction");
  EXPECT_GE(r.max_mass_kg, 0.3);
  EXPECT_LE(r.max_mass_kg, r.bounds.binding_mass_kg + r.resolution_kg)
      << "bound " << r.bounds.binding_mass_kg << " resolution " << r.resolution_kg;
  const auto s = read_summary_json(o->exercise->folder().summary_path());
  EXPECT_DOUBLE_EQ(s["results"]["max_mass"]["value"].get<double>(), r.max_mass_kg);
  EXPECT_EQ(s["status"], "ok") << s.dump();
  std::cout << o->out.str();
}

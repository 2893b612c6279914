#include "dofbox/robot/robot_gait.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

namespace dofbox {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

class RobotGait : public ::testing::Test {
 protected:
  RobotDescription inchworm_ = load_robot_description(robot_file("inchworm"));
};

const char* two_frames = R"([gait]
name = "t"
robot = "inchworm"
period_s = 2.0
interpolation = "linear"
[[keyframe]]
phase = 0.0
[keyframe.angles_deg]
m1 = 0.0
m2 = 10.0
m3 = 0.0
m4 = 0.0
m5 = 0.0
m6 = 0.0
[[keyframe]]
phase = 0.5
[keyframe.angles_deg]
m1 = 20.0
m2 = -10.0
m3 = 0.0
m4 = 0.0
m5 = 0.0
m6 = 0.0
)";

TEST_F(RobotGait, ShippedWaveLoads) {
  const Gait g = load_gait(gait_file("inchworm_wave"), inchworm_);
  EXPECT_EQ(g.robot, "inchworm");
  EXPECT_EQ(g.keyframes.size(), 72u);
  EXPECT_DOUBLE_EQ(g.period_s, 4.31);
  EXPECT_EQ(g.interpolation, GaitInterpolation::cubic);
  // The cubic passes through the keyframes and is periodic.
  for (const GaitKeyframe& k : g.keyframes) {
    const auto a = g.angles_rad(k.phase * g.period_s);
    for (std::size_t j = 0; j < a.size(); ++j) EXPECT_NEAR(a[j], k.angles_rad[j], 1e-12);
  }
  const auto a0 = g.angles_rad(0.3);
  const auto a1 = g.angles_rad(0.3 + 3 * g.period_s);
  for (std::size_t j = 0; j < a0.size(); ++j) EXPECT_NEAR(a0[j], a1[j], 1e-9);
  // Straight (issue 10): modules k and k + 3 (opposite lanes) carry the same wave; every
  // joint swings between the crest 80 + 8 deg and the trough -80 + 8 deg of
  // scripts/make_gaits.py's f(u) = 80 sin(2 pi u) - 8 cos(4 pi u).
  double crest = -1, trough = 1;
  for (double t = 0.0; t < g.period_s; t += 0.01) {
    const auto a = g.angles_rad(t);
    for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(a[j], a[j + 3], 1e-12) << t << " " << j;
    for (double q : a) {
      crest = std::max(crest, q);
      trough = std::min(trough, q);
    }
  }
  EXPECT_NEAR(crest, 88 * deg, 0.5 * deg);
  EXPECT_NEAR(trough, -72 * deg, 0.5 * deg);
  EXPECT_LT(crest, 90 * deg) << "inside the module's range (handout 3.2.1)";
}

TEST_F(RobotGait, LinearInterpolationAndReversal) {
  const Gait g = parse_gait(two_frames, "t.toml", inchworm_);
  EXPECT_NEAR(g.angles_rad(0.5)[0], 10 * deg, 1e-12);   // phase 0.25
  EXPECT_NEAR(g.angles_rad(1.5)[0], 10 * deg, 1e-12);   // phase 0.75, back down
  EXPECT_NEAR(g.angles_rad(1.0)[1], -10 * deg, 1e-12);
  // Backwards: phase p plays the forward phase 1 - p.
  for (double t = 0.0; t < 2.0; t += 0.1) {
    const auto b = g.angles_rad(t, GaitDirection::backwards);
    const auto f = g.angles_rad(2.0 - t);
    for (std::size_t j = 0; j < b.size(); ++j) EXPECT_NEAR(b[j], f[j], 1e-12);
  }
}

void expect_gait_error(const RobotDescription& robot, const std::string& text, const std::string& marker,
                       const std::string& what) {
  const auto path = std::filesystem::temp_directory_path() / "robot_gait_bad.toml";
  {
    std::ofstream out(path);
    out << text;
  }
  const auto pos = text.find(marker);
  ASSERT_NE(pos, std::string::npos) << marker;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
  const std::string where = path.string() + ":" + std::to_string(line) + ": ";
  try {
    load_gait(path, robot);
    FAIL() << "no error for " << marker;
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what() << " expected " << where;
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what() << " expected " << what;
  }
  std::filesystem::remove(path);
}

std::string with(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

TEST_F(RobotGait, Errors) {
  const std::string t = two_frames;
  expect_gait_error(inchworm_, with(t, "m2 = -10.0", "m2 = -100.0"), "m2 = -100.0", "out of range");
  expect_gait_error(inchworm_, with(t, "m2 = -10.0", "m2 = -10.0\nm7 = 1.0"), "m7 = 1.0", "unknown key");
  expect_gait_error(inchworm_, with(t, "phase = 0.5", "phase = 0.0"), "phase = 0.0\n[keyframe.angles_deg]\nm1 = 20",
                    "must be > the previous");
  expect_gait_error(inchworm_, with(t, "robot = \"inchworm\"", "robot = \"dog\""), "robot = \"dog\"",
                    "but the robot is \"inchworm\"");
  expect_gait_error(inchworm_, with(t, "interpolation = \"linear\"", "interpolation = \"spline\""),
                    "interpolation = \"spline\"", "must be \"linear\" or \"cubic\"");
}

}  // namespace
}  // namespace dofbox

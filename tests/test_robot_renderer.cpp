// Headless rendering for real (issue 11): MuJoCo's renderer on Mesa's EGL (llvmpipe),
// the photo of a design that is not blank and shows the modules' colours, and a video
// whose frame count and duration ffprobe confirms.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dofbox/base/install_paths.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/sim_robot/robot_look.hpp"
#include "dofbox/sim_robot/robot_mjcf.hpp"
#include "dofbox/sim_robot/robot_renderer.hpp"
#include "dofbox/sim_robot/robot_video.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

using namespace dofbox;

namespace {

RobotDescription inchworm() { return load_robot_description(robot_file("inchworm")); }
ModuleParameters module() { return nominal_module_parameters(); }

std::string run(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(command.c_str(), "r"), pclose);
  char buf[512];
  while (p && fgets(buf, sizeof buf, p.get())) out += buf;
  return out;
}

// Pixels whose colour is near `rgb` (0..1) in hue: the channel order matches and the
// dominant channel leads by 40.
std::size_t pixels_like(const RgbImage& img, std::array<double, 3> rgb) {
  const int dom = rgb[0] >= rgb[1] && rgb[0] >= rgb[2] ? 0 : rgb[1] >= rgb[2] ? 1 : 2;
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    const int c[3] = {img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      if (k != dom && c[dom] < c[k] + 40) ok = false;
    }
    if (ok) ++n;
  }
  return n;
}

}  // namespace

TEST(RobotRenderer, PhotoOfTheInchwormIsNotBlankAndShowsModuleColours) {
  const std::string problem = headless_gl_problem();
  ASSERT_EQ(problem, "") << "headless OpenGL (EGL, Mesa) is part of the toolkit: scripts/install-deps.sh";
  const RobotDescription robot = inchworm();
  const std::string mjcf = robot_mjcf(robot, module());
  const RgbImage iso = photograph_mjcf(mjcf, PhotoView::iso, 1280, 720);
  ASSERT_EQ(iso.width, 1280);
  ASSERT_EQ(iso.height, 720);
  const ImageStatistics s = image_statistics(iso);
  EXPECT_GT(s.mean, 60.0) << "lit, not black";
  EXPECT_GT(s.sd, 10.0);
  // A blank (one-colour) picture has 0: the robot and the checker floor differ from the corner.
  EXPECT_GT(s.fraction_unlike_corner, 0.05);
  // Module 1 is tab:blue, module 4 tab:red (robot_look.hpp).
  EXPECT_GT(pixels_like(iso, module_colour_rgb(0)), 500u);
  EXPECT_GT(pixels_like(iso, module_colour_rgb(3)), 500u);
  // PNG round trip.
  const auto path = std::filesystem::temp_directory_path() / "dofbox_test_photo.png";
  write_png(path, iso);
  const RgbImage back = read_png(path);
  EXPECT_EQ(back.rgb, iso.rgb);
  std::filesystem::remove(path);
}

TEST(RobotRenderer, ViewsDiffer) {
  const std::string mjcf = robot_mjcf(inchworm(), module());
  const RgbImage side = photograph_mjcf(mjcf, PhotoView::side, 640, 360);
  const RgbImage top = photograph_mjcf(mjcf, PhotoView::top, 640, 360);
  EXPECT_NE(side.rgb, top.rgb);
  // From above, the floor fills the picture: almost nothing like the sky's corner... but
  // the robot's colours are there.
  EXPECT_GT(pixels_like(top, module_colour_rgb(0)), 100u);
}

TEST(RobotVideo, FrameCountAndDurationMatchFfprobe) {
  const RobotDescription robot = inchworm();
  RobotWorld world(robot, module());
  const auto mp4 = std::filesystem::temp_directory_path() / "dofbox_test_video.mp4";
  const auto sheet = std::filesystem::temp_directory_path() / "dofbox_test_frames.png";
  std::filesystem::remove(mp4);
  VideoOptions options;
  options.title = "test";
  RobotVideo video(mp4, options);
  world.set_step_observer([&](const RobotWorld& w) { video.offer(w, w.time_s()); });
  video.annotate("command", "settling");
  world.step_for(1.0);
  const std::int64_t taken = video.frames_taken();
  // One frame at the first step, then one every 1/30 s up to 1 s.
  EXPECT_NEAR(static_cast<double>(taken), 30.0, 1.0);
  const RobotVideo::Result r = video.finish(sheet);
  EXPECT_EQ(r.frames, taken);
  EXPECT_DOUBLE_EQ(r.duration_s, static_cast<double>(taken) / 30.0);
  const std::string probe = run("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                                "stream=codec_name,width,height,r_frame_rate,nb_read_frames -show_entries "
                                "format=duration -of default=nw=1 '" + mp4.string() + "'");
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=960"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=540"), std::string::npos) << probe;
  EXPECT_NE(probe.find("r_frame_rate=30/1"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=" + std::to_string(taken) + "\n"), std::string::npos) << probe;
  const auto d = probe.find("duration=");
  ASSERT_NE(d, std::string::npos) << probe;
  EXPECT_NEAR(std::stod(probe.substr(d + 9)), r.duration_s, 0.5 / 30) << probe;
  const RgbImage contact = read_png(sheet);
  EXPECT_GT(contact.width, 1000);
  EXPECT_GT(image_statistics(contact).sd, 10.0);
  std::filesystem::remove(mp4);
  std::filesystem::remove(sheet);
}

TEST(RobotVideo, MissingEncoderIsRenderUnavailable) {
  VideoOptions options;
  options.ffmpeg = "dofbox-no-such-ffmpeg";
  EXPECT_THROW(RobotVideo(std::filesystem::temp_directory_path() / "x.mp4", options), RenderUnavailable);
}

TEST(RobotRenderer, RenderIntoReusesTheImageAndDrawsWhatRenderDraws) {
  // A video renders thousands of frames into one image: no allocation per frame, and the
  // same pixels as a fresh render of the same pose and camera.
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  std::unique_ptr<mjModel, ModelDeleter> model(load_mjcf_model(robot_mjcf(inchworm(), module())));
  RenderOptions options;
  options.width = 320;
  options.height = 180;
  RobotRenderer renderer(*model, options);
  const CameraView iso = renderer.photo_camera(PhotoView::iso);
  const CameraView top = renderer.photo_camera(PhotoView::top);
  RgbImage frame;
  renderer.render_into(frame, iso, "time", "1.00 s");
  ASSERT_EQ(frame.rgb.size(), 320u * 180u * 3u);
  const std::uint8_t* storage = frame.rgb.data();
  renderer.render_into(frame, top);
  EXPECT_EQ(frame.rgb.data(), storage) << "the second frame reused the first one's storage";
  EXPECT_EQ(frame.rgb, renderer.render(top).rgb);
  renderer.render_into(frame, iso, "time", "1.00 s");
  EXPECT_EQ(frame.rgb, renderer.render(iso, "time", "1.00 s").rgb);
  EXPECT_NE(frame.rgb, renderer.render(top).rgb);
}

// Headless rendering for real (issue 11): MuJoCo's renderer on Mesa's EGL (llvmpipe),
// the photo of a design that is not blank and shows the modules' colours, and a video
// whose frame count and duration ffprobe confirms.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dofbox/base/install_paths.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/robot/robot_description.hpp"
#include "dofbox/sim_robot/film_strip.hpp"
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

// The joint colour (robot_look.hpp, a yellow) lit or in shade: red and green high, green
// well above orange's share of red, blue low.
std::size_t joint_coloured_pixels(const RgbImage& img) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    const double r = img.rgb[i], g = img.rgb[i + 1], b = img.rgb[i + 2];
    if (r > 120 && g > 0.68 * r && g < 0.95 * r && b < 0.35 * g) ++n;
  }
  return n;
}

std::size_t distinct_colours(const RgbImage& img) {
  std::vector<std::uint32_t> c;
  c.reserve(img.rgb.size() / 3);
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    c.push_back(static_cast<std::uint32_t>(img.rgb[i]) << 16 | static_cast<std::uint32_t>(img.rgb[i + 1]) << 8 |
                img.rgb[i + 2]);
  }
  std::sort(c.begin(), c.end());
  return static_cast<std::size_t>(std::unique(c.begin(), c.end()) - c.begin());
}

double luminance(const RgbImage& img, int x, int y) {
  const std::uint8_t* p = img.rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                                                static_cast<std::size_t>(x));
  return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}

// Box around the robot's pixels: the coloured ones (modules, joints); floor, sky, labels
// and connectors are grey.
struct PixelBox {
  int x0{1 << 30}, y0{1 << 30}, x1{-1}, y1{-1};
};
PixelBox coloured_box(const RgbImage& img) {
  PixelBox b;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p =
          img.rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x));
      if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 70) {
        b.x0 = std::min(b.x0, x);
        b.y0 = std::min(b.y0, y);
        b.x1 = std::max(b.x1, x);
        b.y1 = std::max(b.y1, y);
      }
    }
  }
  return b;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

}  // namespace

// The photos show what a module is: the joint in its own colour on every module (output
// plate and axle cap), at least 0.2 % of the frame for the inchworm's six.
TEST(RobotRenderer, PhotoShowsTheJointsInTheJointColour) {
  const std::string mjcf = robot_mjcf(inchworm(), module());
  const RgbImage iso = photograph_mjcf(mjcf, PhotoView::iso, 1280, 720);
  EXPECT_GT(joint_coloured_pixels(iso), static_cast<std::size_t>(0.002 * 1280 * 720));
  // No module colour passes for the joint's.
  for (std::size_t m = 0; m < 6; ++m) {
    RgbImage swatch{1, 1, {}};
    const auto c = module_colour_rgb(m);
    for (double v : c) swatch.rgb.push_back(static_cast<std::uint8_t>(std::lround(255 * v)));
    EXPECT_EQ(joint_coloured_pixels(swatch), 0u) << "module colour " << m;
  }
}

// Multisampling (offsamples 4) in the photos: edges blend the colours on either side, so
// the picture holds many more distinct colours than the same one rendered without it.
TEST(RobotRenderer, PhotoEdgesAreAntiAliased) {
  ModelPtr model(load_mjcf_model(robot_mjcf(inchworm(), module())));
  RenderOptions options;
  options.width = 1280;
  options.height = 720;
  options.multisamples = 4;
  options.shadows = true;
  options.module_labels = true;
  options.scale_bar = true;
  std::size_t with = 0, without = 0;
  {
    RobotRenderer renderer(*model, options);
    const RgbImage img = renderer.render(renderer.photo_camera(PhotoView::iso));
    // photograph_mjcf is this renderer with these options.
    EXPECT_EQ(img.rgb, photograph_mjcf(robot_mjcf(inchworm(), module()), PhotoView::iso).rgb);
    with = distinct_colours(img);
  }
  {
    options.multisamples = 0;
    RobotRenderer renderer(*model, options);
    without = distinct_colours(renderer.render(renderer.photo_camera(PhotoView::iso)));
  }
  EXPECT_GT(static_cast<double>(with), 1.3 * static_cast<double>(without)) << with << " against " << without;
}

// Framing: in every view of both designs the robot's pixels reach across at least 60 % of
// the frame's width or height, and stay off its edges.
TEST(RobotRenderer, PhotosFitTheRobotsBoundingBox) {
  for (const char* design : {"inchworm", "dog"}) {
    const std::string mjcf = robot_mjcf(load_robot_description(robot_file(design)), module());
    for (PhotoView view : {PhotoView::iso, PhotoView::side, PhotoView::top}) {
      const RgbImage img = photograph_mjcf(mjcf, view, 640, 360);
      const PixelBox b = coloured_box(img);
      ASSERT_GE(b.x1, 0) << design << " " << photo_view_name(view);
      const double fill_w = static_cast<double>(b.x1 - b.x0 + 1) / img.width;
      const double fill_h = static_cast<double>(b.y1 - b.y0 + 1) / img.height;
      EXPECT_GT(std::max(fill_w, fill_h), 0.6) << design << " " << photo_view_name(view) << ": " << fill_w << " x "
                                                << fill_h;
      EXPECT_GT(b.x0, 2) << design << " " << photo_view_name(view);
      EXPECT_GT(b.y0, 2) << design << " " << photo_view_name(view);
      EXPECT_LT(b.x1, img.width - 3) << design << " " << photo_view_name(view);
      EXPECT_LT(b.y1, img.height - 3) << design << " " << photo_view_name(view);
    }
  }
}

// The scale bar and the module labels: each adds dark pixels (black blocks, dark label
// panels) where the picture without it has none, and the labels white text on them.
TEST(RobotRenderer, ScaleBarAndLabelsAreDrawn) {
  ModelPtr model(load_mjcf_model(robot_mjcf(inchworm(), module())));
  RenderOptions options;
  options.width = 640;
  options.height = 360;
  auto dark_pixels = [](const RgbImage& img) {
    std::size_t n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += luminance(img, x, y) < 30 ? 1 : 0;
    return n;
  };
  RobotRenderer plain(*model, options);
  const CameraView camera = plain.photo_camera(PhotoView::iso);
  const std::size_t base = dark_pixels(plain.render(camera));
  options.scale_bar = true;
  RobotRenderer with_bar(*model, options);
  EXPECT_GT(dark_pixels(with_bar.render(with_bar.photo_camera(PhotoView::iso))), base + 100);
  options.scale_bar = false;
  options.module_labels = true;
  RobotRenderer labelled(*model, options);
  const RgbImage a = plain.render(camera);
  const RgbImage b = labelled.render(camera);
  std::size_t changed = 0, white_text = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (std::abs(luminance(a, x, y) - luminance(b, x, y)) > 20) {
        ++changed;
        white_text += luminance(b, x, y) > 200 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(changed, 6u * 300u) << "six labels";
  EXPECT_GT(white_text, 6u * 40u);
}

// The overlay at the video's 960 x 540: a dark panel (luminance well below the floor's)
// with white text at least 12 pixels tall per line, three lines for three fields.
TEST(RobotRenderer, OverlayIsLegibleAt960x540) {
  ModelPtr model(load_mjcf_model(robot_mjcf(inchworm(), module())));
  RenderOptions options;
  RobotRenderer renderer(*model, options);
  const CameraView camera = renderer.photo_camera(PhotoView::top);  // floor behind the panel
  const RgbImage plain = renderer.render(camera);
  const RgbImage img = renderer.render(camera, "time\ncommand\ncentre of mass moved", "1.00 s\nforwards\n+12 mm");
  PixelBox panel;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (std::abs(luminance(img, x, y) - luminance(plain, x, y)) > 30) {
        panel.x0 = std::min(panel.x0, x);
        panel.y0 = std::min(panel.y0, y);
        panel.x1 = std::max(panel.x1, x);
        panel.y1 = std::max(panel.y1, y);
      }
    }
  }
  ASSERT_GE(panel.x1, 0);
  EXPECT_LT(panel.x0, 40);
  EXPECT_LT(panel.y0, 40);
  EXPECT_GT(panel.y1 - panel.y0, 3 * 16) << "three lines of >= 16 pixels";
  EXPECT_GT(panel.x1 - panel.x0, 200);
  std::vector<double> lum;
  std::size_t bright = 0;
  std::vector<int> rows_with_text;
  for (int y = panel.y0; y <= panel.y1; ++y) {
    bool text = false;
    for (int x = panel.x0; x <= panel.x1; ++x) {
      const double l = luminance(img, x, y);
      lum.push_back(l);
      if (l > 190) {
        ++bright;
        text = true;
      }
    }
    if (text) rows_with_text.push_back(y);
  }
  std::nth_element(lum.begin(), lum.begin() + static_cast<long>(lum.size() / 2), lum.end());
  EXPECT_LT(lum[lum.size() / 2], 70.0) << "the panel is dark";
  EXPECT_GT(image_statistics(plain).mean, 150.0) << "on a light floor";
  EXPECT_GT(bright, 500u);
  // The first line's text: a run of consecutive rows with bright pixels, >= 12 tall.
  int run = 1, best = 1;
  for (std::size_t i = 1; i < rows_with_text.size(); ++i) {
    run = rows_with_text[i] == rows_with_text[i - 1] + 1 ? run + 1 : 1;
    best = std::max(best, run);
  }
  EXPECT_GE(best, 12);
}

// The film strip: one tile per frame in three columns, the same camera for all (the
// tiles of two poses differ, two tiles of one pose do not).
TEST(FilmStrip, TilesShowTheirPosesFromOneCamera) {
  const RobotDescription robot = inchworm();
  RobotWorld world(robot, module());
  std::vector<FilmStripFrame> frames;
  frames.push_back(film_strip_frame(world, "0/2 T"));
  world.set_joint_angles_rad(std::vector<double>(robot.modules.size(), 0.5));
  frames.push_back(film_strip_frame(world, "1/2 T"));
  frames.push_back(frames.back());
  FilmStripOptions options;
  options.tile_width = 320;
  options.tile_height = 160;
  const RgbImage strip = film_strip(world, frames, options);
  EXPECT_EQ(strip.width, 3 * 320 + 4 * 4);
  EXPECT_EQ(strip.height, 160 + 2 * 4);
  auto tile = [&](int i) {
    std::vector<std::uint8_t> t;
    for (int y = 4; y < 4 + 160; ++y) {
      const auto* row = strip.rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(strip.width) +
                                                static_cast<std::size_t>(4 + i * (320 + 4)));
      t.insert(t.end(), row, row + 3 * 320);
    }
    return t;
  };
  EXPECT_NE(tile(0), tile(1));
  EXPECT_EQ(tile(1), tile(2));
  EXPECT_THROW(film_strip(world, {}), RangeError);
}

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
  ModelPtr model(load_mjcf_model(robot_mjcf(inchworm(), module())));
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

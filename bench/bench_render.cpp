// Cost of the video of a simulated run (issue 11), on the inchworm playing its wave gait:
//   (a) render:          RobotRenderer at 960x540 (pose + mjv_updateScene + mjr_render +
//                        readPixels), frames/s, no encoding;
//   (b) render + encode: RobotVideo as the exercises use it (render thread, ffmpeg
//                        libx264 through a pipe) while the world steps, frames of
//                        video per wall second and the wall time against the same
//                        stepping without a video;
//   (c) an exercise:     ex09 (--run forward:N) with the video and with --no-video,
//                        wall time of each (best of --repeats), when --bin is given;
//   (d) the live view:   frames/s drawn by RobotViewWindow (a GLFW window: run under
//                        xvfb-run or on a desktop) while the gait steps at real time
//                        (RealTimePacer, as --view does), at the window's 30 frames/s
//                        cap and uncapped; "skipped: no display" without one;
//   (e) the bench video: a real bench's video is rendered after the run from the kept
//                        encoder poses (BenchPoses): the gait's joint angles at a bus
//                        cycle rate of 100 Hz posed by EncoderPosedRobot (base by
//                        contact odometry), poses/s, then fed to RobotVideo, frames/s.
// Target: >= 30 frames of video per wall second (a video at least as fast as real time).
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/base/real_time_pacer.hpp"
#include "dofbox/robot/robot_gait.hpp"
#include "dofbox/sim_robot/encoder_posed_robot.hpp"
#include "dofbox/sim_robot/gait_playback.hpp"
#include "dofbox/sim_robot/robot_renderer.hpp"
#include "dofbox/sim_robot/robot_video.hpp"
#include "dofbox/sim_robot/robot_view_window.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

double run_wall_s(const std::string& command) {
  const auto start = std::chrono::steady_clock::now();
  const int rc = std::system(command.c_str());
  const double s = seconds_since(start);
  if (rc != 0) {
    std::fprintf(stderr, "bench_render: '%s' failed (%d)\n", command.c_str(), rc);
    std::exit(1);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Frames/s of the simulated robot's video: render, render + encode, and an exercise's slowdown"};
  double simulated_s = 10.0;
  int repeats = 2;
  std::string bin;
  int width = 960;
  int height = 540;
  app.add_option("--seconds", simulated_s, "simulated time of the stepping runs [s]")->check(CLI::Range(1.0, 600.0));
  app.add_option("--repeats", repeats, "runs per case; the best is reported")->check(CLI::Range(1, 20));
  app.add_option("--bin", bin, "folder of the exercise programs: also time ex09 with and without video");
  app.add_option("--width", width, "frame width [px]")->check(CLI::Range(16, 3840));
  app.add_option("--height", height, "frame height [px]")->check(CLI::Range(16, 2160));
  CLI11_PARSE(app, argc, argv);

  using namespace dofbox;
  const std::string problem = headless_gl_problem();
  if (!problem.empty()) {
    std::fprintf(stderr, "bench_render: no headless OpenGL here (%s)\n", problem.c_str());
    return 1;
  }
  const ModuleParameters module = nominal_module_parameters();
  const RobotDescription robot = load_robot_description(robot_file("inchworm"));
  const Gait gait = load_gait(gait_file("inchworm_wave"), robot);
  const int fps = 30;
  fmt::print("bench_render: inchworm, wave gait, {} x {}, {} frames/s of simulated time; load average {}\n", width,
             height, fps, load_average());

  // (a) Rendering alone: the poses of a gait played for simulated_s, one every 1/30 s,
  // with the look of the exercises' videos (VideoOptions' defaults) and, for the cost of
  // each, with the photos' 4x multisampling and with shadows added.
  std::string gl;
  const VideoOptions video_look;
  struct Look {
    const char* name;
    int multisamples;
    bool shadows;
  };
  const Look looks[] = {{"the video's look", video_look.multisamples, video_look.shadows},
                        {"as the photos, 4 samples", 4, video_look.shadows},
                        {"with shadows", video_look.multisamples, true}};
  for (const Look& look : looks) {
    double best_render_fps = 0;
    for (int r = 0; r < repeats; ++r) {
      RobotWorld world(robot, module);
      play_gait_with_pd(world, gait, GaitDirection::forwards);
      RenderOptions options;
      options.width = width;
      options.height = height;
      options.multisamples = look.multisamples;
      options.shadows = look.shadows;
      options.module_labels = video_look.module_labels;
      RobotRenderer renderer(world.model(), options);
      gl = renderer.gl_renderer();
      const CameraView camera = renderer.photo_camera(PhotoView::iso);
      const auto frames = static_cast<long>(simulated_s * fps);
      const long steps_per_frame = std::lround(1.0 / (fps * world.timestep_s()));
      double render_s = 0;
      for (long f = 0; f < frames; ++f) {
        for (long k = 0; k < steps_per_frame; ++k) world.step();
        const auto start = std::chrono::steady_clock::now();
        renderer.pose(world.data().qpos);
        const RgbImage image = renderer.render(camera, "time\ncommand", "1.00 s\nforward");
        render_s += seconds_since(start);
      }
      best_render_fps = std::max(best_render_fps, static_cast<double>(frames) / render_s);
    }
    fmt::print("  (a) render only ({}, {}: {} samples, shadows {}): {:.1f} frames/s\n", gl, look.name,
               look.multisamples, look.shadows ? "on" : "off", best_render_fps);
  }

  // (b) Stepping with and without RobotVideo.
  double best_plain_s = 1e300;
  double best_video_s = 1e300;
  std::int64_t frames = 0;
  const auto mp4 = std::filesystem::temp_directory_path() / "dofbox_bench_render.mp4";
  for (int r = 0; r < repeats; ++r) {
    {
      RobotWorld world(robot, module);
      play_gait_with_pd(world, gait, GaitDirection::forwards);
      const auto start = std::chrono::steady_clock::now();
      world.step_for(simulated_s);
      best_plain_s = std::min(best_plain_s, seconds_since(start));
    }
    {
      RobotWorld world(robot, module);
      play_gait_with_pd(world, gait, GaitDirection::forwards);
      VideoOptions options;
      options.width = width;
      options.height = height;
      const auto start = std::chrono::steady_clock::now();
      RobotVideo video(mp4, options);
      world.set_step_observer([&](const RobotWorld& w) { video.offer(w, w.time_s()); });
      video.annotate("command", "forward");
      world.step_for(simulated_s);
      const RobotVideo::Result result = video.finish({});
      best_video_s = std::min(best_video_s, seconds_since(start));
      frames = result.frames;
    }
  }
  std::filesystem::remove(mp4);
  const double video_fps = static_cast<double>(frames) / best_video_s;
  fmt::print("  (b) step {:.0f} s + render + encode (libx264 veryfast): {} frames in {:.2f} s = {:.1f} frames of video "
             "per wall second ({:.2f}x real time; target >= 30 frames/s: {})\n",
             simulated_s, frames, best_video_s, video_fps, video_fps / fps, video_fps >= 30 ? "met" : "NOT met");
  fmt::print("      stepping alone {:.3f} s: the video costs {:.1f}x the simulation\n", best_plain_s,
             best_video_s / best_plain_s);

  if (!bin.empty()) {
    const auto out = std::filesystem::temp_directory_path() / "dofbox_bench_render_results";
    const std::string base = fmt::format("'{}/ex09_gait_control' --yes --run forward:6 --out '{}' > /dev/null", bin,
                                         out.string());
    double best_on = 1e300;
    double best_off = 1e300;
    for (int r = 0; r < repeats; ++r) {
      best_off = std::min(best_off, run_wall_s(base + " --no-video"));
      best_on = std::min(best_on, run_wall_s(base));
    }
    std::filesystem::remove_all(out);
    fmt::print("  (c) ex09 --run forward:6: {:.2f} s with the video, {:.2f} s with --no-video ({:.2f}x)\n", best_on,
               best_off, best_on / best_off);
  }
  // (d) The live view: the window's drawing rate while the physics runs at real time.
  auto live_view = [&](double max_frames_per_s, double seconds) -> std::string {
    ViewOptions options;
    options.width = width;
    options.height = height;
    options.title = "bench_render";
    options.max_frames_per_s = max_frames_per_s;
    RobotViewWindow window(options);  // ViewUnavailable without a display
    RobotWorld world(robot, module);
    play_gait_with_pd(world, gait, GaitDirection::forwards);
    RealTimePacer pacer(1.0);
    world.set_step_observer([&](const RobotWorld& w) {
      window.offer(w, w.time_s());
      pacer.hold(w.time_s());
    });
    world.step_for(seconds);
    window.close();
    const double span = window.drawing_span_s();
    const double drawn_fps = span > 0 ? static_cast<double>(window.frames_drawn() - 1) / span : 0.0;
    return fmt::format("{:.1f} frames/s ({} frames, {})", drawn_fps, window.frames_drawn(), window.gl_renderer());
  };
  try {
    const double seconds = std::max(2.0, simulated_s / 2);
    const std::string capped = live_view(30.0, seconds);
    const std::string uncapped = live_view(1000.0, seconds);
    fmt::print("  (d) live view, {:.0f} s of gait at real time: {} at the window's cap of 30; uncapped {}\n", seconds,
               capped, uncapped);
  } catch (const ViewUnavailable& e) {
    fmt::print("  (d) live view: skipped: no display ({})\n", e.what());
  }

  // (e) The bench video: encoder poses at 100 Hz, posed with the base by contact
  // odometry, then rendered and encoded (what the exercise does after a bench run).
  {
    ModuleDrivenWorld sim = make_module_driven_world(robot, module);
    play_gait_with_modules(sim, gait, GaitDirection::forwards);
    std::vector<std::vector<double>> cycles;
    const long steps_per_cycle = std::lround(0.01 / sim.world->timestep_s());
    for (double t = 0; t < simulated_s; t += 0.01) {
      for (long k = 0; k < steps_per_cycle; ++k) sim.world->step();
      std::vector<double> q(sim.world->joint_count());
      for (std::size_t j = 0; j < q.size(); ++j) q[j] = sim.world->joint_angle_rad(j);
      cycles.push_back(std::move(q));
    }
    double best_pose_s = 1e300;
    double best_bench_video_s = 1e300;
    std::int64_t bench_frames = 0;
    double moved_m = 0;
    for (int r = 0; r < repeats; ++r) {
      {
        EncoderPosedRobot posed(robot);
        const auto start = std::chrono::steady_clock::now();
        for (const auto& q : cycles) posed.pose(q);
        best_pose_s = std::min(best_pose_s, seconds_since(start));
        moved_m = posed.moved_m();
      }
      {
        VideoOptions options;
        options.width = width;
        options.height = height;
        const auto start = std::chrono::steady_clock::now();
        EncoderPosedRobot posed(robot);
        RobotVideo video(mp4, options);
        video.annotate("pose", "from encoder readings");
        for (std::size_t i = 0; i < cycles.size(); ++i) video.offer(posed.pose(cycles[i]), 0.01 * static_cast<double>(i + 1));
        const RobotVideo::Result result = video.finish({});
        best_bench_video_s = std::min(best_bench_video_s, seconds_since(start));
        bench_frames = result.frames;
      }
    }
    std::filesystem::remove(mp4);
    fmt::print("  (e) bench video from encoder poses: {} bus cycles (100 Hz) posed in {:.3f} s ({:.0f} poses/s, the "
               "base moved {:+.0f} mm by contact odometry); posed + rendered + encoded: {} frames in {:.2f} s = {:.1f} "
               "frames/s\n",
               cycles.size(), best_pose_s, static_cast<double>(cycles.size()) / best_pose_s, moved_m * 1e3,
               bench_frames, best_bench_video_s, static_cast<double>(bench_frames) / best_bench_video_s);
  }
  fmt::print("load average at the end: {}\n", load_average());
  return 0;
}

#pragma once
// A video of the simulated robot: H.264 in an MP4 file, made by ffmpeg fed raw RGB
// frames through a pipe, rendered by RobotRenderer on a thread of its own.
//
//   RobotVideo video("/tmp/run.mp4");              // throws RenderUnavailable
//   bench.set_step_observer([&](const RobotWorld& w, double t) { video.offer(w, t); });
//   video.annotate("command", "forwards");
//   ...
//   video.finish("figures/frames.png");           // the MP4 is complete after this
//
// Frames: one every 1 / fps of the time given to offer() (simulated time), the first
// at the first offer; frame k shows the state at the first offered time >= t0 + k / fps.
// The file therefore lasts frames / fps seconds of simulated time, played in real time.
// offer() copies the joint positions and returns; the render thread poses its own
// copy of the model, so the physics (and the results) do not change with the video.
// When the render thread falls behind by `queue_frames`, offer() waits: no frame is
// ever dropped.
//
// Camera: from the front right above (azimuth 120, elevation -25 deg), following the
// robot's centre of mass (first-order lag, 0.5 s) at the distance where the robot's
// bounding box in its first pose fills 70 % of the frame. Overlay (top left, on a dark
// translucent panel): simulated time, the annotation (the command: forwards / stop /
// backwards, a payload mass, ...), and "centre of mass moved": the robot's centre of
// mass displacement along x since the world was made, the quantity ex08-ex10 report
// as the robot's displacement (RobotWorld::centre_of_mass_m).
//
// Ctrl-C: ffmpeg runs in a process group of its own, so the terminal's SIGINT does
// not reach it; finish() after an interrupt still closes a playable file.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dofbox/sim_robot/robot_renderer.hpp"

namespace dofbox {

class RobotWorld;

struct VideoOptions {
  int width{960};
  int height{540};
  int fps{30};
  std::string ffmpeg{"ffmpeg"};   // looked up on PATH
  std::string preset{"veryfast"}; // x264 preset
  int contact_sheet_frames{8};    // frames.png: this many evenly spaced frames (2 rows)
  int queue_frames{6};
  /// Look (RenderOptions): MSAA samples, shadows, module labels. The defaults keep a
  /// video at >= 30 frames per wall second on 2 cores without a GPU: llvmpipe's
  /// multisampling (any number of samples) and shadows each cost a multiple of the
  /// frame (bench_render (a)), so the video has neither; photos and film strips do.
  int multisamples{0};
  bool shadows{false};
  bool module_labels{true};
  /// Added before the overlay lines (e.g. the exercise's name).
  std::string title;
};

class RobotVideo {
 public:
  /// Starts ffmpeg writing `mp4_path` and the render thread. Throws RenderUnavailable
  /// (one line) when there is no headless OpenGL or no ffmpeg on PATH, RangeError on
  /// bad options.
  explicit RobotVideo(std::filesystem::path mp4_path, VideoOptions options = {});
  /// Without finish(): closes the stream as finish({}) would, errors swallowed.
  ~RobotVideo();
  RobotVideo(const RobotVideo&) = delete;
  RobotVideo& operator=(const RobotVideo&) = delete;

  /// The world's state at `time_s` (non-decreasing over calls; a new world, e.g. after
  /// RobotBench::restart(), may come at any call). Takes a frame when one is due.
  void offer(const RobotWorld& world, double time_s);
  /// The overlay line `key` (e.g. "command", "payload") shows `text` from the next
  /// frame on (thread-safe). Lines appear in the order their keys were first given.
  void annotate(const std::string& key, const std::string& text);

  struct Result {
    std::int64_t frames{};
    double duration_s{};        // frames / fps
    std::filesystem::path mp4;
    std::string problem;        // empty: complete; else why the video is incomplete
  };
  /// Waits for every frame to be encoded and ffmpeg to end; writes the contact sheet
  /// to `contact_sheet_png` unless empty (or no frame was taken). Idempotent. Throws
  /// Error when ffmpeg failed or the sheet cannot be written.
  Result finish(const std::filesystem::path& contact_sheet_png);

  std::int64_t frames_taken() const;
  /// Time of the last frame taken [s] (offer's time base), or -1.
  double last_frame_time_s() const;
  const VideoOptions& options() const { return options_; }

 private:
  struct Impl;
  VideoOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// The contact sheet: `frames` laid out in `columns` columns, each scaled to
/// tile_width (aspect kept), a 4-pixel white gap. Throws Error on no frames.
RgbImage contact_sheet(const std::vector<RgbImage>& frames, int columns, int tile_width);

}  // namespace dofbox

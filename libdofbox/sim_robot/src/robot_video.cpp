#include "dofbox/sim_robot/robot_video.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/sim_robot/overlay_lines.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

extern char** environ;

namespace dofbox {
namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using SharedModel = std::shared_ptr<const mjModel>;

struct FrameRequest {
  SharedModel model;   // the world's model (a copy); a new one means a new world
  std::vector<double> qpos;
  double time_s{};
  double moved_m{};
  OverlayLines lines;
  bool end{false};
};

// 2x2 box filter, repeated until the width is at most `width`.
RgbImage shrink(const RgbImage& in, int width) {
  RgbImage img = in;
  while (img.width > width && img.width >= 2 && img.height >= 2) {
    RgbImage half;
    half.width = img.width / 2;
    half.height = img.height / 2;
    half.rgb.resize(static_cast<std::size_t>(half.width) * static_cast<std::size_t>(half.height) * 3);
    for (int y = 0; y < half.height; ++y) {
      for (int x = 0; x < half.width; ++x) {
        for (int c = 0; c < 3; ++c) {
          auto at = [&](int yy, int xx) {
            return static_cast<int>(
                img.rgb[(static_cast<std::size_t>(yy) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(xx)) * 3 +
                        static_cast<std::size_t>(c)]);
          };
          const int sum = at(2 * y, 2 * x) + at(2 * y, 2 * x + 1) + at(2 * y + 1, 2 * x) + at(2 * y + 1, 2 * x + 1);
          half.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(half.width) + static_cast<std::size_t>(x)) * 3 +
                   static_cast<std::size_t>(c)] = static_cast<std::uint8_t>((sum + 2) / 4);
        }
      }
    }
    img = std::move(half);
  }
  return img;
}

}  // namespace

RgbImage contact_sheet(const std::vector<RgbImage>& frames, int columns, int tile_width) {
  if (frames.empty()) throw Error("contact_sheet: no frames");
  std::vector<RgbImage> tiles;
  for (const RgbImage& f : frames) tiles.push_back(shrink(f, tile_width));
  const int tw = tiles.front().width;
  const int th = tiles.front().height;
  const int gap = 4;
  const int cols = std::max(1, std::min(columns, static_cast<int>(tiles.size())));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  RgbImage sheet;
  sheet.width = cols * tw + (cols + 1) * gap;
  sheet.height = rows * th + (rows + 1) * gap;
  sheet.rgb.assign(static_cast<std::size_t>(sheet.width) * static_cast<std::size_t>(sheet.height) * 3, 255);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const RgbImage& t = tiles[i];
    const int x0 = gap + static_cast<int>(i % static_cast<std::size_t>(cols)) * (tw + gap);
    const int y0 = gap + static_cast<int>(i / static_cast<std::size_t>(cols)) * (th + gap);
    for (int y = 0; y < std::min(th, t.height); ++y) {
      std::memcpy(&sheet.rgb[(static_cast<std::size_t>(y0 + y) * static_cast<std::size_t>(sheet.width) + static_cast<std::size_t>(x0)) * 3],
                  &t.rgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(t.width) * 3],
                  static_cast<std::size_t>(std::min(tw, t.width)) * 3);
    }
  }
  return sheet;
}

struct RobotVideo::Impl {
  VideoOptions options;
  std::filesystem::path mp4;
  pid_t ffmpeg_pid{-1};
  int pipe_fd{-1};

  // Producer side (offer), under `mutex`.
  mutable std::mutex mutex;
  std::condition_variable changed;
  std::deque<FrameRequest> queue;
  const mjModel* last_world_model{nullptr};
  SharedModel model_copy;
  double start_x_m{};
  double next_frame_s{};
  bool started{false};
  std::int64_t frames{};
  double last_frame_s{-1.0};
  OverlayLines lines;
  bool finished{false};
  Result result;

  // Render thread state.
  std::thread thread;
  std::string problem;  // first failure of the render thread (under mutex)
  struct Kept {
    std::int64_t index;
    RgbImage image;
  };
  std::vector<Kept> kept;  // thumbnails for the contact sheet (render thread, then finish)
  std::int64_t keep_stride{1};
  RgbImage last_frame;
  std::int64_t rendered{};

  void start_ffmpeg() {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(fmt::format("RobotVideo: pipe: {}", std::strerror(errno)));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    // A process group of its own: the terminal's Ctrl-C reaches us, not ffmpeg, and
    // finish() closes the file properly.
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    const std::string size = fmt::format("{}x{}", options.width, options.height);
    const std::string rate = fmt::format("{}", options.fps);
    std::vector<std::string> args = {options.ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                     "-f", "rawvideo", "-pix_fmt", "rgb24", "-video_size", size,
                                     "-framerate", rate, "-i", "pipe:0", "-c:v", "libx264",
                                     "-preset", options.preset, "-crf", "23", "-pix_fmt", "yuv420p",
                                     "-r", rate, "-movflags", "+faststart", "-f", "mp4", mp4.string()};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = ::posix_spawnp(&ffmpeg_pid, options.ffmpeg.c_str(), &actions, &attributes, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    ::close(fds[0]);
    if (rc != 0) {
      ::close(fds[1]);
      ffmpeg_pid = -1;
      throw RenderUnavailable(fmt::format("cannot start '{}' ({}); Debian: apt-get install ffmpeg", options.ffmpeg,
                                          std::strerror(rc)));
    }
    pipe_fd = fds[1];
  }

  // Returns false (and sets problem) when ffmpeg stopped reading.
  bool write_all(const std::uint8_t* data, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(pipe_fd, data, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        set_problem(fmt::format("ffmpeg stopped reading frames ({})", std::strerror(errno)));
        return false;
      }
      data += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }

  void set_problem(const std::string& p) {
    std::lock_guard lock(mutex);
    if (problem.empty()) problem = p;
  }

  // Thumbnails of every keep_stride-th frame, at most 4 per contact-sheet frame: the
  // stride doubles (and every other kept one goes) when there are more. The last frame
  // is kept whole (a copy), shrunk only at the end.
  void keep(std::int64_t index, const RgbImage& frame) {
    const std::size_t limit = 4 * static_cast<std::size_t>(std::max(1, options.contact_sheet_frames));
    if (index % keep_stride == 0) kept.push_back({index, shrink(frame, 480)});
    if (kept.size() > limit) {
      keep_stride *= 2;
      std::erase_if(kept, [&](const Kept& k) { return k.index % keep_stride != 0; });
    }
    last_frame = frame;
  }

  void render_loop() {
    // SIGPIPE from a write to an ffmpeg that died is this thread's: blocked, the write
    // returns EPIPE instead of killing the program.
    sigset_t pipe_set;
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_set, nullptr);
    std::unique_ptr<RobotRenderer> renderer;
    const mjModel* renderer_model = nullptr;
    SharedModel hold;
    CameraView camera;
    RgbImage frame;  // every frame is rendered into this one image
    bool broken = false;
    for (;;) {
      FrameRequest request;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return !queue.empty(); });
        request = std::move(queue.front());
        queue.pop_front();
        changed.notify_all();
      }
      if (request.end) break;
      if (broken) continue;
      try {
        const bool new_world = request.model.get() != renderer_model;
        if (new_world) {
          renderer.reset();
          RenderOptions ro;
          ro.width = options.width;
          ro.height = options.height;
          ro.multisamples = options.multisamples;
          ro.shadows = options.shadows;
          ro.module_labels = options.module_labels;
          renderer = std::make_unique<RobotRenderer>(*request.model, ro);
          renderer_model = request.model.get();
          hold = request.model;
        }
        renderer->pose(request.qpos.data());
        const Eigen::Vector3d com = renderer->robot_centre_of_mass_m();
        if (new_world && rendered == 0) {
          // Framed on the first pose with room to move and rise.
          CameraView direction;
          direction.azimuth_deg = 120.0;
          direction.elevation_deg = -25.0;
          camera = renderer->framed_camera(direction, 0.7);
        } else {
          // Follow the robot: first-order lag of 0.5 s on the horizontal position.
          const double a = 1.0 - std::exp(-(1.0 / options.fps) / 0.5);
          camera.lookat_m.x() += a * (com.x() - camera.lookat_m.x());
          camera.lookat_m.y() += a * (com.y() - camera.lookat_m.y());
        }
        std::string left = "time";
        std::string right = fmt::format("{:.2f} s", request.time_s);
        request.lines.append_to(left, right);
        left += "\ncentre of mass moved";
        right += fmt::format("\n{:+.0f} mm", request.moved_m * 1e3);
        if (!options.title.empty()) {
          left = options.title + "\n" + left;
          right = " \n" + right;
        }
        renderer->render_into(frame, camera, left, right);
        if (!write_all(frame.rgb.data(), frame.rgb.size())) {
          broken = true;
          continue;
        }
        keep(rendered, frame);
        ++rendered;
      } catch (const std::exception& e) {
        set_problem(e.what());
        broken = true;
      }
    }
    renderer.reset();
  }

  void push(FrameRequest request) {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return queue.size() < static_cast<std::size_t>(options.queue_frames); });
    queue.push_back(std::move(request));
    changed.notify_all();
  }

  Result close(const std::filesystem::path& sheet) {
    {
      std::lock_guard lock(mutex);
      if (finished) return result;
      finished = true;
    }
    FrameRequest end;
    end.end = true;
    {
      std::lock_guard lock(mutex);
      queue.push_back(std::move(end));
      changed.notify_all();
    }
    if (thread.joinable()) thread.join();
    if (pipe_fd >= 0) ::close(pipe_fd);
    pipe_fd = -1;
    int status = 0;
    if (ffmpeg_pid > 0) {
      while (::waitpid(ffmpeg_pid, &status, 0) < 0 && errno == EINTR) {
      }
      ffmpeg_pid = -1;
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        set_problem(fmt::format("ffmpeg ended with status {}", WIFEXITED(status) ? WEXITSTATUS(status) : -1));
      }
    }
    result.frames = rendered;
    result.duration_s = static_cast<double>(rendered) / options.fps;
    result.mp4 = mp4;
    {
      std::lock_guard lock(mutex);
      result.problem = problem;
    }
    if (!sheet.empty() && rendered > 0) {
      // Evenly spaced frames, the last one included.
      std::vector<RgbImage> pick;
      const int n = std::max(1, options.contact_sheet_frames);
      const std::int64_t last = rendered - 1;
      for (int i = 0; i < n; ++i) {
        const std::int64_t want = n == 1 ? last : (last * i) / (n - 1);
        if (want == last && !last_frame.rgb.empty()) {
          pick.push_back(shrink(last_frame, 480));
          continue;
        }
        auto best = std::min_element(kept.begin(), kept.end(), [&](const Kept& a, const Kept& b) {
          return std::llabs(a.index - want) < std::llabs(b.index - want);
        });
        if (best != kept.end()) pick.push_back(best->image);
      }
      write_png(sheet, contact_sheet(pick, (n + 1) / 2, 480));
    }
    return result;
  }
};

RobotVideo::RobotVideo(std::filesystem::path mp4_path, VideoOptions options)
    : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  if (options_.width < 16 || options_.height < 16 || options_.width % 2 != 0 || options_.height % 2 != 0) {
    throw RangeError(fmt::format("RobotVideo: size {} x {} must be even and >= 16", options_.width, options_.height));
  }
  if (options_.fps < 1 || options_.fps > 240) throw RangeError(fmt::format("RobotVideo: fps {} not in 1..240", options_.fps));
  if (options_.queue_frames < 1) throw RangeError("RobotVideo: queue_frames must be >= 1");
  const std::string gl = headless_gl_problem();
  if (!gl.empty()) throw RenderUnavailable(gl);
  impl_->options = options_;
  impl_->mp4 = std::move(mp4_path);
  impl_->start_ffmpeg();
  impl_->thread = std::thread([this] { impl_->render_loop(); });
}

RobotVideo::~RobotVideo() {
  try {
    impl_->close({});
  } catch (...) {
  }
}

void RobotVideo::offer(const RobotWorld& world, double time_s) {
  std::unique_lock lock(impl_->mutex);
  if (impl_->finished) return;
  const mjModel* m = &world.model();
  const bool new_world = m != impl_->last_world_model;
  if (!impl_->started) {
    impl_->started = true;
    impl_->next_frame_s = time_s;
  }
  if (new_world) {
    impl_->last_world_model = m;
    impl_->model_copy = SharedModel(mj_copyModel(nullptr, m), ModelDeleter{});
    impl_->start_x_m = world.centre_of_mass_m().x();
  }
  if (time_s + 1e-9 < impl_->next_frame_s) return;
  FrameRequest r;
  r.model = impl_->model_copy;
  r.qpos.assign(world.data().qpos, world.data().qpos + m->nq);
  r.time_s = time_s;
  r.moved_m = world.centre_of_mass_m().x() - impl_->start_x_m;
  r.lines = impl_->lines;
  // The next frame is due 1 / fps later; after a gap (no offers for a while) the
  // video goes on from now rather than repeating frames.
  const double period = 1.0 / options_.fps;
  impl_->next_frame_s += period;
  if (impl_->next_frame_s <= time_s) impl_->next_frame_s = time_s + period;
  ++impl_->frames;
  impl_->last_frame_s = time_s;
  lock.unlock();
  impl_->push(std::move(r));
}

void RobotVideo::annotate(const std::string& key, const std::string& text) {
  std::lock_guard lock(impl_->mutex);
  impl_->lines.set(key, text);
}

RobotVideo::Result RobotVideo::finish(const std::filesystem::path& contact_sheet_png) {
  Result r = impl_->close(contact_sheet_png);
  if (!r.problem.empty()) throw Error("video " + r.mp4.string() + ": " + r.problem);
  return r;
}

std::int64_t RobotVideo::frames_taken() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->frames;
}

double RobotVideo::last_frame_time_s() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->last_frame_s;
}

}  // namespace dofbox

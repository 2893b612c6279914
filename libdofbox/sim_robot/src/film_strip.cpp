#include "dofbox/sim_robot/film_strip.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/sim_robot/robot_video.hpp"
#include "dofbox/sim_robot/robot_world.hpp"

namespace dofbox {

FilmStripFrame film_strip_frame(const RobotWorld& world, std::string caption) {
  const mjData& d = world.data();
  return {std::vector<double>(d.qpos, d.qpos + world.model().nq), std::move(caption)};
}

RgbImage film_strip(const RobotWorld& world, const std::vector<FilmStripFrame>& frames,
                    const FilmStripOptions& options) {
  const mjModel& model = world.model();
  if (frames.empty()) throw RangeError("film_strip: no frames");
  RenderOptions ro;
  ro.width = options.tile_width;
  ro.height = options.tile_height;
  ro.multisamples = 4;
  ro.shadows = true;
  ro.scale_bar = true;
  RobotRenderer renderer(model, ro);
  // One camera for all tiles: the side view framing every pose's bounding box.
  std::vector<Eigen::Vector3d> points;
  for (const FilmStripFrame& f : frames) {
    if (f.qpos.size() != static_cast<std::size_t>(model.nq)) {
      throw RangeError(fmt::format("film_strip: a frame has {} joint positions, the model {}", f.qpos.size(), model.nq));
    }
    renderer.pose(f.qpos.data());
    const std::vector<Eigen::Vector3d> p = renderer.robot_points_m();
    points.insert(points.end(), p.begin(), p.end());
  }
  renderer.pose(frames.front().qpos.data());
  const double x0 = renderer.robot_centre_of_mass_m().x();
  CameraView side;
  side.azimuth_deg = 90.0;
  side.elevation_deg = -8.0;
  const CameraView camera = renderer.framed_camera(side, 0.9, points);
  std::vector<RgbImage> tiles;
  tiles.reserve(frames.size());
  for (const FilmStripFrame& f : frames) {
    renderer.pose(f.qpos.data());
    const double moved_mm = (renderer.robot_centre_of_mass_m().x() - x0) * 1e3;
    tiles.push_back(renderer.render(camera, "t\ncentre of mass moved", f.caption + fmt::format("\n{:+.1f} mm", moved_mm)));
  }
  return contact_sheet(tiles, options.columns, options.tile_width);
}

}  // namespace dofbox

#pragma once
// A movement sequence as a film strip (handout 5.4.3.2: "design and represent (drawings)
// the different movement sequences"): the robot rendered from the side at several
// instants of one gait period (t = 0, T/8, ..., T), one fixed camera for every tile so
// the strip shows how far the robot travels, each tile captioned with its instant and
// the centre of mass displacement since the first tile.
#include <string>
#include <vector>

#include "dofbox/sim_robot/robot_renderer.hpp"

namespace dofbox {

class RobotWorld;

struct FilmStripFrame {
  std::vector<double> qpos;  // model.nq joint positions
  std::string caption;       // the instant, e.g. "3/8 T = 0.75 s"
};

struct FilmStripOptions {
  int tile_width{640};
  int tile_height{300};
  int columns{3};
};

/// The world's present pose (its joint positions), captioned.
FilmStripFrame film_strip_frame(const RobotWorld& world, std::string caption);

/// Renders `frames` of `world`'s robot (its model; side view, shadows, 4x multisampling, scale
/// bar) and lays them out in `columns` columns (contact_sheet). The camera is aimed at
/// the middle of the robot's bounding boxes over all frames and frames all of them.
/// Throws RenderUnavailable without a headless OpenGL, RangeError on no frames.
RgbImage film_strip(const RobotWorld& world, const std::vector<FilmStripFrame>& frames,
                    const FilmStripOptions& options = {});

}  // namespace dofbox

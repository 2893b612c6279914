#pragma once
// No-slip odometry of any robot in its walking plane (exercise 10, handout 5.5.2.1):
// from the robot's shape alone - points of its body (e.g. every module's box corners
// from the joint angles, robot_kinematics.hpp) projected onto the plane of the walk, x
// along the walking direction, z up - it estimates how far the robot has walked,
// assuming that a point on the floor does not slip.
//
// Each update: the shape rests on the edge of its convex hull under its centre of mass
// (of the edges whose perpendicular from the centre of mass falls inside them, the one
// whose outward normal is nearest to the previous support's: the robot rocks, it does
// not flip over; at the first update the one nearest to straight down). The points on
// that edge are the stance points. No slip: of the stance points that were on the floor
// at the previous update, the one nearest the centre of mass (the most weight on it: the
// others slide first) keeps its x; when every stance point is new, the one nearest the
// centre of mass keeps the x the previous update placed it at. The estimate is the
// centre of mass x so placed.
// Ignored, which comparing the estimate with the true displacement shows: slip,
// dynamics (a foot in the air because the robot is moving), and a roll out of the plane
// (gaits whose left and right sides differ).
#include <cstddef>
#include <vector>

namespace dofbox {

/// A point in the walking plane [m]: x along the walking direction, z up.
struct WalkPlanePoint {
  double x_m{};
  double z_m{};
};

/// A rigid motion in the walking plane: turn by `angle_rad` (counter-clockwise, from +x
/// towards +z), then move by (shift_x_m, lift_z_m).
struct WalkPlanePlacement {
  double angle_rad{};
  double shift_x_m{};
  double lift_z_m{};
  WalkPlanePoint apply(const WalkPlanePoint& p) const;
};

class ContactOdometry {
 public:
  /// Feeds the shape: `points` in any frame of the body in which the walking plane is
  /// (x, z) [m] and the centre of mass `com` in the same frame; returns the estimated
  /// centre-of-mass x [m]. The first update places the centre of mass at x0_m. The
  /// points must keep their order between updates (point i is the same body point).
  /// Throws RangeError for fewer than 2 points or a changed number of points.
  double update(const std::vector<WalkPlanePoint>& points, const WalkPlanePoint& com, double x0_m);

  /// The estimate of the last update [m].
  double x_m() const { return x_m_; }
  /// Indices of the stance points of the last update.
  const std::vector<std::size_t>& stance() const { return stance_; }
  /// Where the last update put the shape: its points, so moved, rest on the support
  /// edge with the support on z = 0 and the estimate's x (identity before the first).
  const WalkPlanePlacement& placement() const { return placement_; }
  /// The stance point the last update kept in place (the one whose x did not change).
  std::size_t anchor() const { return anchor_; }

  /// Where another shape of the same body (the same points, e.g. the pose it was
  /// commanded to) would stand at this moment, without updating: on its own support edge
  /// (the one nearest the last support, as update() chooses), the support on z = 0, and
  /// along x so that the last update's anchor point keeps its x. Before the first update
  /// its centre of mass is put at x = 0. Throws RangeError as update() does; a degenerate
  /// shape gets placement().
  WalkPlanePlacement place(const std::vector<WalkPlanePoint>& points, const WalkPlanePoint& com) const;

 private:
  struct Support {
    bool found{false};
    double angle_rad{};    // turn that makes the support's outward normal point down
    double floor_level{};  // the support's z once turned
    double normal_x{}, normal_z{};
  };
  Support find_support(const std::vector<WalkPlanePoint>& points, const WalkPlanePoint& com) const;

  bool started_{false};
  double normal_x_{0.0}, normal_z_{-1.0};  // outward normal of the last support edge, body frame
  std::vector<std::size_t> stance_;
  std::vector<double> world_x_;        // every point's x at the last update
  double x_m_{};
  WalkPlanePlacement placement_{};
  std::size_t anchor_{0};
};

}  // namespace dofbox

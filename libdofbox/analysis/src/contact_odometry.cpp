#include "dofbox/analysis/contact_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Core>
#include <fmt/format.h>

#include "dofbox/base/errors.hpp"

namespace dofbox {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Indices of the convex hull, counter-clockwise (Andrew's monotone chain).
std::vector<std::size_t> convex_hull(const std::vector<Eigen::Vector2d>& p) {
  std::vector<std::size_t> idx(p.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return p[a].x() < p[b].x() || (p[a].x() == p[b].x() && p[a].y() < p[b].y());
  });
  std::vector<std::size_t> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i : idx) {
    while (k >= 2 && cross(p[h[k - 2]], p[h[k - 1]], p[i]) <= 1e-12) --k;
    h[k++] = i;
  }
  for (std::size_t t = idx.size() - 1, lower = k + 1; t-- > 0;) {
    const std::size_t i = idx[t];
    while (k >= lower && cross(p[h[k - 2]], p[h[k - 1]], p[i]) <= 1e-12) --k;
    h[k++] = i;
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

}  // namespace

WalkPlanePoint WalkPlanePlacement::apply(const WalkPlanePoint& p) const {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * p.x_m - s * p.z_m + shift_x_m, s * p.x_m + c * p.z_m + lift_z_m};
}

ContactOdometry::Support ContactOdometry::find_support(const std::vector<WalkPlanePoint>& points,
                                                       const WalkPlanePoint& com_xz) const {
  std::vector<Eigen::Vector2d> p;
  p.reserve(points.size());
  for (const WalkPlanePoint& q : points) p.emplace_back(q.x_m, q.z_m);
  const Eigen::Vector2d com(com_xz.x_m, com_xz.z_m);
  const Eigen::Vector2d previous_normal(normal_x_, normal_z_);
  if (p.size() < 2) throw RangeError(fmt::format("ContactOdometry: {} points, need >= 2", p.size()));
  if (started_ && p.size() != world_x_.size()) {
    throw RangeError(fmt::format("ContactOdometry: {} points, the first update had {}", p.size(), world_x_.size()));
  }
  const std::vector<std::size_t> hull = convex_hull(p);
  // The support edge: the perpendicular from the centre of mass falls inside it; of
  // those, the outward normal nearest to the previous one.
  double best = -2.0;
  Eigen::Vector2d a = p.front(), normal = previous_normal;
  for (std::size_t e = 0; e < hull.size(); ++e) {
    const Eigen::Vector2d& pa = p[hull[e]];
    const Eigen::Vector2d& pb = p[hull[(e + 1) % hull.size()]];
    const Eigen::Vector2d d = pb - pa;
    const double len = d.norm();
    if (len < 1e-9) continue;
    const double s = (com - pa).dot(d) / (len * len);
    if (s < 0.0 || s > 1.0) continue;
    const Eigen::Vector2d n(d.y() / len, -d.x() / len);  // outward for a counter-clockwise hull
    const double score = n.dot(previous_normal);
    if (score > best) {
      best = score;
      a = pa;
      normal = n;
    }
  }
  Support support;
  if (best < -1.5) return support;  // degenerate shape
  support.found = true;
  support.normal_x = normal.x();
  support.normal_z = normal.y();
  // Rotate the body so that the support's normal points straight down (0, -1).
  support.angle_rad = std::atan2(-1.0, 0.0) - std::atan2(normal.y(), normal.x());
  const double c = std::cos(support.angle_rad), s = std::sin(support.angle_rad);
  support.floor_level = s * a.x() + c * a.y();
  return support;
}

double ContactOdometry::update(const std::vector<WalkPlanePoint>& points, const WalkPlanePoint& com_xz, double x0) {
  const Support support = find_support(points, com_xz);
  if (!support.found) return x_m_;  // degenerate shape: keep the estimate
  std::vector<Eigen::Vector2d> p;
  p.reserve(points.size());
  for (const WalkPlanePoint& q : points) p.emplace_back(q.x_m, q.z_m);
  const Eigen::Vector2d com(com_xz.x_m, com_xz.z_m);
  normal_x_ = support.normal_x;
  normal_z_ = support.normal_z;
  const double c = std::cos(support.angle_rad), s = std::sin(support.angle_rad);
  auto x_of = [&](const Eigen::Vector2d& q) { return c * q.x() - s * q.y(); };
  const double floor_level = support.floor_level;
  std::vector<std::size_t> stance;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::abs((s * p[i].x() + c * p[i].y()) - floor_level) < 1e-6) stance.push_back(i);
  }
  // The stance point that sticks: of those already down, the one nearest the centre of
  // mass (it carries the most weight, so the others slide first); if all are new, the
  // one nearest the centre of mass, where the previous update had it.
  const double com_x = x_of(com);
  auto nearest = [&](const std::vector<std::size_t>& among) {
    std::size_t best_i = among.front();
    for (std::size_t i : among) {
      if (std::abs(x_of(p[i]) - com_x) < std::abs(x_of(p[best_i]) - com_x)) best_i = i;
    }
    return best_i;
  };
  double shift = 0.0;
  if (!started_) {
    shift = x0 - com_x;
    anchor_ = nearest(stance);
    started_ = true;
  } else {
    std::vector<std::size_t> kept;
    for (std::size_t i : stance) {
      if (std::find(stance_.begin(), stance_.end(), i) != stance_.end()) kept.push_back(i);
    }
    anchor_ = nearest(kept.empty() ? stance : kept);
    shift = world_x_[anchor_] - x_of(p[anchor_]);
  }
  world_x_.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) world_x_[i] = x_of(p[i]) + shift;
  stance_ = std::move(stance);
  x_m_ = com_x + shift;
  placement_ = {support.angle_rad, shift, -floor_level};
  return x_m_;
}

WalkPlanePlacement ContactOdometry::place(const std::vector<WalkPlanePoint>& points, const WalkPlanePoint& com) const {
  const Support support = find_support(points, com);
  if (!support.found) return placement_;
  WalkPlanePlacement out{support.angle_rad, 0.0, -support.floor_level};
  const WalkPlanePoint turned = out.apply(started_ ? points[anchor_] : com);
  out.shift_x_m = (started_ ? world_x_[anchor_] : 0.0) - turned.x_m;
  return out;
}

}  // namespace dofbox

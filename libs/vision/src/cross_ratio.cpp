#include "visform/vision/cross_ratio.hpp"

#include <Eigen/Geometry>

namespace visform::vision {

namespace {

Eigen::Vector3d h(const Eigen::Vector2d& p) { return {p.x(), p.y(), 1.0}; }

// Intersection of line(a, b) and line(c, d) in homogeneous coordinates.
Eigen::Vector3d meet(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& d) {
  return a.cross(b).cross(c.cross(d));
}

Eigen::Vector2d euclid(const Eigen::Vector3d& p) { return p.head<2>() / p.z(); }

}  // namespace

Eigen::Vector2d crossRatioPoint(const Eigen::Vector2d& p0, const Eigen::Vector2d& pm,
                                const Eigen::Vector2d& p1, double x) {
  const Eigen::Vector2d dir = p1 - p0;
  const double L = dir.norm();
  const double n = (pm - p0).dot(dir) / L;  // signed distance of the midpoint image
  const double s = n * L * x / (L * (1.0 - x) - n * (1.0 - 2.0 * x));
  return p0 + dir * (s / L);
}

CrossRatioGrid::CrossRatioGrid(const Eigen::Vector2d& nw, const Eigen::Vector2d& ne,
                               const Eigen::Vector2d& se, const Eigen::Vector2d& sw)
    : nw_(nw), ne_(ne), se_(se), sw_(sw) {
  const Eigen::Vector3d NW = h(nw), NE = h(ne), SE = h(se), SW = h(sw);
  const Eigen::Vector3d qc = meet(NW, SE, SW, NE);  // eq 4.5
  // Vanishing points (possibly at infinity: third coordinate ~ 0, still fine
  // as homogeneous points).
  const Eigen::Vector3d v1 = meet(SE, SW, NE, NW);  // horizontal edges
  const Eigen::Vector3d v2 = meet(NE, SE, NW, SW);  // vertical edges
  qc_ = euclid(qc);
  // eq 4.6–4.9; the lines through qc towards v1 (horizontal) and v2 (vertical).
  qw_ = euclid(NW.cross(SW).cross(v1.cross(qc)));
  qe_ = euclid(NE.cross(SE).cross(v1.cross(qc)));
  qn_ = euclid(NW.cross(NE).cross(v2.cross(qc)));
  qs_ = euclid(SW.cross(SE).cross(v2.cross(qc)));
}

Eigen::Vector2d CrossRatioGrid::map(double a, double b) const {
  // Points alpha_N, alpha_S on the north and south edges, beta_W, beta_E on
  // the west and east edges (eq 4.12–4.15), then eq 4.16.
  const Eigen::Vector2d aN = crossRatioPoint(nw_, qn_, ne_, a);
  const Eigen::Vector2d aS = crossRatioPoint(sw_, qs_, se_, a);
  const Eigen::Vector2d bW = crossRatioPoint(nw_, qw_, sw_, b);
  const Eigen::Vector2d bE = crossRatioPoint(ne_, qe_, se_, b);
  return euclid(meet(h(aN), h(aS), h(bW), h(bE)));
}

}  // namespace visform::vision

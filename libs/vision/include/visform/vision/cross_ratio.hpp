#pragma once
// Projective sampling of a marker from its four image corners by cross
// ratios (§4.2.5, eq 4.5–4.16): the image of any marker point (a, b) with
// a, b in [0, 1] (a to the right, b downwards, from the top-left corner) is
// found without forming the homography — it is the same map.

#include <Eigen/Core>
#include <array>

namespace visform::vision {

class CrossRatioGrid {
 public:
  // Image corners NW (top-left), NE, SE, SW.
  CrossRatioGrid(const Eigen::Vector2d& nw, const Eigen::Vector2d& ne, const Eigen::Vector2d& se,
                 const Eigen::Vector2d& sw);

  // Image point of the marker point (a, b); also valid slightly outside [0, 1]^2.
  Eigen::Vector2d map(double a, double b) const;

  // The constructed points of eq 4.5–4.9 (for tests and drawing).
  Eigen::Vector2d centre() const { return qc_; }
  Eigen::Vector2d north() const { return qn_; }
  Eigen::Vector2d south() const { return qs_; }
  Eigen::Vector2d west() const { return qw_; }
  Eigen::Vector2d east() const { return qe_; }

 private:
  Eigen::Vector2d nw_, ne_, se_, sw_;
  Eigen::Vector2d qc_, qn_, qs_, qw_, qe_;
};

// The point at model parameter x in [0, 1] (0 at p0, 1/2 at the imaged
// midpoint pm, 1 at p1) on the image segment p0-p1, from the cross-ratio
// invariant Cr(p0, x; pm, p1) (eq 4.10–4.15). With signed distances the
// thesis' two cases (x before or after the midpoint) are one formula:
// s = n L x / (L (1 - x) - n (1 - 2x)), n = |pm - p0|, L = |p1 - p0|.
Eigen::Vector2d crossRatioPoint(const Eigen::Vector2d& p0, const Eigen::Vector2d& pm,
                                const Eigen::Vector2d& p1, double x);

}  // namespace visform::vision

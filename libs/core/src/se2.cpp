#include "visform/core/se2.hpp"

#include <cmath>

#include "visform/core/angles.hpp"

namespace visform::core {

Pose2 Pose2::compose(const Pose2& o) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * o.x - s * o.y, y + s * o.x + c * o.y, wrapAngle(theta + o.theta)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-c * x - s * y, s * x - c * y, wrapAngle(-theta)};
}

Eigen::Vector2d Pose2::transform(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
}

Eigen::Vector2d Pose2::inverseTransform(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  const double dx = p.x() - x, dy = p.y() - y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

Eigen::Vector2d Pose2::ahead(double d) const {
  return {x + d * std::cos(theta), y + d * std::sin(theta)};
}

bool Pose2::isFinite() const {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta);
}

Pose2 relative(const Pose2& a, const Pose2& b) { return a.inverse().compose(b); }

double distance(const Pose2& a, const Pose2& b) { return std::hypot(b.x - a.x, b.y - a.y); }

}  // namespace visform::core

#include "visform/formation/shape.hpp"

#include <cmath>

namespace visform::formation {

namespace {

double offsetOf(const std::map<int, double>& d, int id) {
  auto it = d.find(id);
  return it == d.end() ? 0.0 : it->second;
}

// Camera point c of a follower with |P_i − c| = a and |P_j − c| = b; the
// intersection behind (smaller x), ties to the left.
std::optional<Eigen::Vector2d> twoCircles(const Eigen::Vector2d& pi, const Eigen::Vector2d& pj,
                                          double a, double b) {
  const Eigen::Vector2d u = pj - pi;
  const double D = u.norm();
  if (D < 1e-9 || D > a + b || D < std::abs(a - b)) return std::nullopt;
  const double along = (a * a - b * b + D * D) / (2.0 * D);
  const double h = std::sqrt(std::max(0.0, a * a - along * along));
  const Eigen::Vector2d e = u / D, n(-e.y(), e.x());
  const Eigen::Vector2d c1 = pi + along * e + h * n, c2 = pi + along * e - h * n;
  if (std::abs(c1.x() - c2.x()) < 1e-9) return c1.y() >= c2.y() ? c1 : c2;
  return c1.x() < c2.x() ? c1 : c2;
}

}  // namespace

std::map<int, ShapePoint> designedShape(const Graph& g, const std::map<int, double>& d) {
  std::map<int, ShapePoint> shape;
  for (int id : g.topologicalOrder()) {
    const Spec* s = g.spec(id);
    if (!s) {
      shape[id] = {Eigen::Vector2d::Zero(), id};
      continue;
    }
    std::optional<Eigen::Vector2d> camera;
    const auto li = shape.find(s->leaders[0]);
    if (li == shape.end()) continue;
    if (s->leaders.size() == 1) {
      // eq 5.1–5.2 with every heading 0: P_leader − c = ell (cos alpha, sin alpha).
      camera = li->second.axle - s->ell * Eigen::Vector2d(std::cos(s->second), std::sin(s->second));
    } else {
      const auto lj = shape.find(s->leaders[1]);
      if (lj == shape.end() || lj->second.root != li->second.root) continue;
      camera = twoCircles(li->second.axle, lj->second.axle, s->ell, s->second);
    }
    if (!camera) continue;
    shape[id] = {*camera - Eigen::Vector2d(offsetOf(d, id), 0.0), li->second.root};
  }
  return shape;
}

std::optional<LfSpec> designedLfSpec(const std::map<int, ShapePoint>& shape, int leader,
                                     int follower, double follower_d) {
  const auto l = shape.find(leader), f = shape.find(follower);
  if (l == shape.end() || f == shape.end() || l->second.root != f->second.root) return std::nullopt;
  const Eigen::Vector2d diff = l->second.axle - (f->second.axle + Eigen::Vector2d(follower_d, 0.0));
  if (diff.norm() < 1e-9) return std::nullopt;
  return LfSpec{diff.norm(), std::atan2(diff.y(), diff.x())};
}

}  // namespace visform::formation

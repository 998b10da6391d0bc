#include "visform/vision/so3.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace visform::vision {

namespace {
constexpr double kSmallAngle = 1e-10;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}

Eigen::Matrix3d expMap(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d s = skew(w);
  double c1 = 1.0;
  double c2 = 0.5;
  if (theta2 > kSmallAngle) {
    const double theta = std::sqrt(theta2);
    c1 = std::sin(theta) / theta;
    c2 = (1.0 - std::cos(theta)) / theta2;
  } else {
    c1 = 1.0 - theta2 / 6.0;
    c2 = 0.5 - theta2 / 24.0;
  }
  return Eigen::Matrix3d::Identity() + c1 * s + c2 * s * s;
}

Eigen::Vector3d logMap(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

std::array<Eigen::Matrix3d, 3> expMapDerivatives(const Eigen::Vector3d& w) {
  std::array<Eigen::Matrix3d, 3> d;
  const double theta2 = w.squaredNorm();
  if (theta2 < kSmallAngle) {
    for (int i = 0; i < 3; ++i) d[i] = skew(Eigen::Vector3d::Unit(i));
    return d;
  }
  const Eigen::Matrix3d R = expMap(w);
  const Eigen::Matrix3d IminusR = Eigen::Matrix3d::Identity() - R;
  const Eigen::Matrix3d W = skew(w);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = w.cross(IminusR.col(i));
    d[i] = (w(i) * W + skew(v)) * R / theta2;
  }
  return d;
}

}  // namespace visform::vision

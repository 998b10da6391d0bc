// Projection ray attraction, eq 4.41–4.42 (§4.3.3.2).
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "visform/vision/pose.hpp"
#include "visform/vision/so3.hpp"

namespace visform::vision {

RigidPose pra(std::span<const Eigen::Vector3d> points3d,
              std::span<const Eigen::Vector2d> normalized, const RigidPose& initial,
              int max_iterations, double tolerance, int* iterations) {
  const int n = static_cast<int>(points3d.size());
  std::vector<Eigen::Vector3d> v(n);
  std::vector<Eigen::Matrix3d> F(n);  // projection onto ray i: v v^T
  Eigen::Matrix3d Fsum = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    v[i] =
        Eigen::Vector3d(normalized[i].x(), normalized[i].y(), 1.0).normalized();  // v_i = M_i/|M_i|
    F[i] = v[i] * v[i].transpose();
    Fsum += F[i];
  }
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d tFactor = (I3 - Fsum / n).inverse() / n;
  auto optimalT = [&](const Eigen::Matrix3d& R) {
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) acc += (F[i] - I3) * (R * points3d[i]);
    return Eigen::Vector3d(tFactor * acc);
  };
  Eigen::Vector3d mu_p = Eigen::Vector3d::Zero();
  for (const auto& p : points3d) mu_p += p;
  mu_p /= n;

  RigidPose pose = initial;
  int it = 0;
  for (; it < max_iterations; ++it) {
    // Depth approximation, eq 4.42: q_i = d_i v_i, d_i = v_i^T (R p_i + t).
    Eigen::Vector3d mu_q = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> q(n);
    for (int i = 0; i < n; ++i) {
      q[i] = F[i] * (pose.R * points3d[i] + pose.t);
      mu_q += q[i];
    }
    mu_q /= n;
    // Pose computation by SVD of H = sum (q_i - mu_q)(p_i - mu_p)^T.
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) H += (q[i] - mu_q) * (points3d[i] - mu_p).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
    if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
    RigidPose next;
    next.R = svd.matrixU() * S * svd.matrixV().transpose();
    next.t = optimalT(next.R);
    const double dR = (next.R - pose.R).norm();
    const double dt = (next.t - pose.t).norm() / std::max(next.t.norm(), 1e-12);
    pose = next;
    if (dR < tolerance && dt < tolerance) {
      ++it;
      break;
    }
  }
  if (iterations) *iterations = it;
  return pose;
}

}  // namespace visform::vision

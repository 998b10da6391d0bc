// Lowe's method, eq 4.43–4.48 (§4.3.3.3): Levenberg–Marquardt on the
// exponential map with the analytic Jacobian.
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "visform/vision/pose.hpp"
#include "visform/vision/so3.hpp"

namespace visform::vision {

Eigen::MatrixXd projectionJacobian(std::span<const Eigen::Vector3d> points3d,
                                   const Eigen::Matrix3d& K, const RigidPose& pose) {
  const int n = static_cast<int>(points3d.size());
  const Eigen::Vector3d w = logMap(pose.R);
  const Eigen::Matrix3d R = expMap(w);
  const auto dR = expMapDerivatives(w);
  Eigen::MatrixXd J(2 * n, 6);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d xc = R * points3d[i] + pose.t;
    const double iz = 1.0 / xc.z();
    // d(u, v)/d x_c from eq 4.43 with u = (k11 x + k12 y)/z + u0, v = k22 y/z + v0.
    Eigen::Matrix<double, 2, 3> dm;
    dm << K(0, 0) * iz, K(0, 1) * iz, -(K(0, 0) * xc.x() + K(0, 1) * xc.y()) * iz * iz, 0.0,
        K(1, 1) * iz, -K(1, 1) * xc.y() * iz * iz;
    for (int k = 0; k < 3; ++k) J.block<2, 1>(2 * i, k) = dm * (dR[k] * points3d[i]);
    J.block<2, 3>(2 * i, 3) = dm;
  }
  return J;
}

RigidPose lowe(std::span<const Eigen::Vector3d> points3d, std::span<const Eigen::Vector2d> pixels,
               const Eigen::Matrix3d& K, const RigidPose& initial, int max_iterations,
               double tolerance, int* iterations) {
  const int n = static_cast<int>(points3d.size());
  auto residual = [&](const RigidPose& p, Eigen::VectorXd& e) {
    double sse = 0.0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d xc = p.R * points3d[i] + p.t;
      if (xc.z() <= 1e-9) return std::numeric_limits<double>::infinity();
      const Eigen::Vector3d m = K * xc;
      e.segment<2>(2 * i) = pixels[i] - m.head<2>() / m.z();  // eq 4.45
      sse += e.segment<2>(2 * i).squaredNorm();
    }
    return sse;
  };
  Eigen::VectorXd e(2 * n), eNew(2 * n);
  Eigen::Matrix<double, 6, 1> theta;
  theta << logMap(initial.R), initial.t;
  RigidPose pose{expMap(theta.head<3>()), theta.tail<3>()};
  double sse = residual(pose, e);
  double lambda = 1e-3;
  int accepted = 0;
  for (int it = 0; it < max_iterations && std::isfinite(sse); ++it) {
    const Eigen::MatrixXd J = projectionJacobian(points3d, K, pose);  // eq 4.48
    const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
    const Eigen::Matrix<double, 6, 1> Jte = J.transpose() * e;
    bool improved = false;
    for (int tries = 0; tries < 10; ++tries) {
      Eigen::Matrix<double, 6, 6> Aug = JtJ;
      Aug.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-12);
      // eq 4.47 with e = m - m_hat (so +J^T e) and Marquardt's diagonal scaling.
      const Eigen::Matrix<double, 6, 1> step = Aug.ldlt().solve(Jte);
      const Eigen::Matrix<double, 6, 1> cand = theta + step;
      const RigidPose candPose{expMap(cand.head<3>()), cand.tail<3>()};
      const double candSse = residual(candPose, eNew);
      if (candSse < sse) {
        const double rel = step.norm() / std::max(theta.norm(), 1e-12);
        theta = cand;
        pose = candPose;
        e = eNew;
        const double gain = sse - candSse;
        sse = candSse;
        lambda = std::max(lambda * 0.2, 1e-12);
        improved = true;
        ++accepted;
        if (rel < tolerance || gain < 1e-30) {
          it = max_iterations;
        }
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;
  }
  if (iterations) *iterations = accepted;
  return pose;
}

}  // namespace visform::vision

// POSIT, Alg. 4 (§4.3.3.1), with the planar branches of Oberkampf et al.
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "visform/vision/pose.hpp"
#include "visform/vision/so3.hpp"

namespace visform::vision {

namespace {

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) S(2, 2) = -1.0;
  return svd.matrixU() * S * svd.matrixV().transpose();
}

// One POSIT pose from the 4-vectors I4 = [r1/tz, tx/tz], J4 = [r2/tz, ty/tz]
// (Alg. 4 with f = 1 on normalized points; y is down so no sign flip).
RigidPose poseFromIJ(const Eigen::Vector4d& I4, const Eigen::Vector4d& J4) {
  const Eigen::Vector3d I = I4.head<3>();
  const Eigen::Vector3d J = J4.head<3>();
  const double nI = I.norm();
  const double nJ = J.norm();
  RigidPose pose;
  const double tz = 1.0 / std::sqrt(nI * nJ);
  const Eigen::Vector3d r1 = I / nI;
  Eigen::Vector3d r2 = J / nJ;
  Eigen::Vector3d r3 = r1.cross(r2);
  Eigen::Matrix3d R;
  R.row(0) = r1;
  R.row(1) = r2;
  R.row(2) = r3.normalized();
  pose.R = nearestRotation(R);
  pose.t = Eigen::Vector3d(I4(3) * tz, J4(3) * tz, tz);
  return pose;
}

struct PositBranch {
  RigidPose pose;
  Eigen::VectorXd eps;
  Eigen::Vector2d root = Eigen::Vector2d::Zero();  // (lambda', mu') of the planar case
};

}  // namespace

std::vector<RigidPose> posit(std::span<const Eigen::Vector3d> points3d,
                             std::span<const Eigen::Vector2d> normalized, int max_iterations,
                             double tolerance, int* iterations) {
  const int n = static_cast<int>(points3d.size());
  std::vector<RigidPose> out;
  if (n < 4 || normalized.size() != points3d.size()) return out;

  // A of eq 4.39 with homogeneous rows [p_i^T, 1]; scale the object part for
  // conditioning.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points3d) centroid += p;
  centroid /= n;
  double spread = 0.0;
  for (const auto& p : points3d) spread = std::max(spread, (p - centroid).norm());
  if (spread <= 0.0) return out;
  Eigen::MatrixXd A(n, 4);
  for (int i = 0; i < n; ++i) A.row(i) << points3d[i].transpose() / spread, 1.0;

  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Vector4d sv = svd.singularValues();
  const bool planar = sv(3) < 1e-9 * sv(0);
  Eigen::Vector4d inv = Eigen::Vector4d::Zero();
  for (int k = 0; k < (planar ? 3 : 4); ++k) inv(k) = 1.0 / sv(k);
  // B = A^+ (eq 4.40's (A^T A)^-1 A^T; the pseudo-inverse also covers rank 3).
  const Eigen::MatrixXd B = svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
  Eigen::Vector4d z = svd.matrixV().col(3);  // null direction [n, -c] when planar

  Eigen::VectorXd x(n), y(n);
  for (int i = 0; i < n; ++i) {
    x(i) = normalized[i].x();
    y(i) = normalized[i].y();
  }

  // Undo the conditioning scale of the object part.
  auto unscale = [spread](Eigen::Vector4d v) {
    v.head<3>() /= spread;
    return v;
  };

  std::vector<PositBranch> branches(planar ? 2 : 1);
  for (auto& b : branches) b.eps = Eigen::VectorXd::Zero(n);  // Alg. 4: start at eps = 0
  int it = 0;
  for (; it < max_iterations; ++it) {
    double change = 0.0;
    for (std::size_t bi = 0; bi < branches.size(); ++bi) {
      PositBranch& br = branches[bi];
      const Eigen::VectorXd xs = x.cwiseProduct(Eigen::VectorXd::Ones(n) + br.eps);
      const Eigen::VectorXd ys = y.cwiseProduct(Eigen::VectorXd::Ones(n) + br.eps);
      const Eigen::Vector4d I0 = B * xs;  // eq 4.40
      const Eigen::Vector4d J0 = B * ys;
      RigidPose pose;
      if (planar) {
        // I = I0 + lambda z, J = J0 + mu z with |I| = |J|, I.J = 0 on the
        // object part: (lambda' + i mu')^2 = |b_p|^2 - |a_p|^2 - 2i a_p.b_p.
        // The first iteration splits into the two signs; afterwards each
        // branch keeps following its own solution.
        const Eigen::Vector3d nrm = z.head<3>().normalized();
        const Eigen::Vector3d a = I0.head<3>();
        const Eigen::Vector3d b = J0.head<3>();
        const Eigen::Vector3d ap = a - a.dot(nrm) * nrm;
        const Eigen::Vector3d bp = b - b.dot(nrm) * nrm;
        const double re = bp.squaredNorm() - ap.squaredNorm();
        const double im = -2.0 * ap.dot(bp);
        const double rho = std::sqrt(std::hypot(re, im));
        const double phi = 0.5 * std::atan2(im, re);
        const double zn = z.head<3>().norm();
        double lp = rho * std::cos(phi);
        double mp = rho * std::sin(phi);
        // Follow the branch: of the two roots +-(lp, mp), the one continuous
        // with this branch's previous root.
        const bool flip = it == 0 ? bi == 1 : lp * br.root.x() + mp * br.root.y() < 0.0;
        if (flip) {
          lp = -lp;
          mp = -mp;
        }
        br.root = Eigen::Vector2d(lp, mp);
        const Eigen::Vector4d I4 = I0 + (lp - a.dot(nrm)) / zn * z;
        const Eigen::Vector4d J4 = J0 + (mp - b.dot(nrm)) / zn * z;
        pose = poseFromIJ(unscale(I4), unscale(J4));
      } else {
        pose = poseFromIJ(unscale(I0), unscale(J0));
      }
      Eigen::VectorXd eps(n);
      for (int i = 0; i < n; ++i) eps(i) = pose.R.row(2).dot(points3d[i]) / pose.t.z();  // eq 4.36
      change = std::max(change, (eps - br.eps).lpNorm<Eigen::Infinity>());
      br.eps = eps;
      br.pose = pose;
    }
    if (change < tolerance) {
      ++it;
      break;
    }
  }
  if (iterations) *iterations = it;

  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<std::pair<double, RigidPose>> scored;
  for (const auto& br : branches) {
    if (!br.pose.t.allFinite() || br.pose.t.z() <= 0.0) continue;
    scored.emplace_back(reprojectionRms(points3d, normalized, K, br.pose), br.pose);
  }
  std::sort(scored.begin(), scored.end(),
            [](const auto& l, const auto& r) { return l.first < r.first; });
  for (auto& s : scored) out.push_back(s.second);
  return out;
}

}  // namespace visform::vision

#include "visform/vision/pose.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "visform/vision/so3.hpp"

namespace visform::vision {

const char* toString(PoseMethod m) {
  switch (m) {
    case PoseMethod::Posit:
      return "posit";
    case PoseMethod::Pra:
      return "pra";
    case PoseMethod::Lowe:
      return "lowe";
  }
  return "?";
}

Eigen::Vector2d project(const Eigen::Matrix3d& K, const RigidPose& pose, const Eigen::Vector3d& p) {
  const Eigen::Vector3d x = K * (pose.R * p + pose.t);
  return x.head<2>() / x.z();
}

double reprojectionRms(std::span<const Eigen::Vector3d> points3d,
                       std::span<const Eigen::Vector2d> pixels, const Eigen::Matrix3d& K,
                       const RigidPose& pose) {
  if (points3d.empty()) return 0.0;
  double sse = 0.0;
  for (std::size_t i = 0; i < points3d.size(); ++i) {
    const Eigen::Vector3d xc = pose.R * points3d[i] + pose.t;
    if (xc.z() <= 0.0) return std::numeric_limits<double>::infinity();
    sse += (project(K, pose, points3d[i]) - pixels[i]).squaredNorm();
  }
  return std::sqrt(sse / static_cast<double>(points3d.size()));
}

namespace {

// The second planar solution (the "flip"): the plane normal reflected about
// the line of sight to the points' centroid, which leaves the weak-perspective
// image unchanged.
RigidPose planarMirror(std::span<const Eigen::Vector3d> points3d, const RigidPose& pose,
                       const Eigen::Vector3d& normalObj) {
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();
  for (const auto& p : points3d) mu += p;
  mu /= static_cast<double>(points3d.size());
  const Eigen::Vector3d c = pose.R * mu + pose.t;
  const Eigen::Vector3d s = c.normalized();
  const Eigen::Vector3d n = pose.R * normalObj;
  const Eigen::Vector3d m = 2.0 * n.dot(s) * s - n;
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(n, m);
  RigidPose out;
  out.R = q.toRotationMatrix() * pose.R;
  out.t = c - out.R * mu;
  return out;
}

// Unit normal of the object points when they are coplanar, zero otherwise.
Eigen::Vector3d planeNormal(std::span<const Eigen::Vector3d> points3d) {
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();
  for (const auto& p : points3d) mu += p;
  mu /= static_cast<double>(points3d.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : points3d) C += (p - mu) * (p - mu).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  if (es.eigenvalues()(0) > 1e-12 * es.eigenvalues()(2)) return Eigen::Vector3d::Zero();
  return es.eigenvectors().col(0);
}

// POSIT's solutions plus, for coplanar points, the mirror of each: the
// branch iteration of the planar case sometimes settles both branches on
// the same side, and the mirror restores the other one for the refiners.
std::vector<RigidPose> positCandidates(std::span<const Eigen::Vector3d> points3d,
                                       std::span<const Eigen::Vector2d> normalized,
                                       const PoseOptions& options, int* iterations) {
  std::vector<RigidPose> c =
      posit(points3d, normalized, options.max_iterations, options.tolerance, iterations);
  const Eigen::Vector3d n = planeNormal(points3d);
  if (n.squaredNorm() > 0.0) {
    const std::size_t k = c.size();
    for (std::size_t i = 0; i < k; ++i) c.push_back(planarMirror(points3d, c[i], n));
  }
  return c;
}

}  // namespace

namespace {

Eigen::Matrix<double, 6, 6> fitCovariance(std::span<const Eigen::Vector3d> points3d,
                                          const Eigen::Matrix3d& K, const RigidPose& pose,
                                          double rms, double pixel_sigma) {
  const int n = static_cast<int>(points3d.size());
  const Eigen::MatrixXd J = projectionJacobian(points3d, K, pose);
  double sigma2 = pixel_sigma * pixel_sigma;
  if (2 * n > 6) sigma2 = std::max(rms * rms * 2.0 * n / (2.0 * n - 6.0), 1e-6 * sigma2);
  const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
  return JtJ.completeOrthogonalDecomposition().pseudoInverse() * sigma2;
}

// Weak-perspective start for PRA alone: the object's centroid on the ray of
// the image centroid at the depth that matches the spreads.
RigidPose praStart(std::span<const Eigen::Vector3d> points3d,
                   std::span<const Eigen::Vector2d> normalized) {
  const int n = static_cast<int>(points3d.size());
  Eigen::Vector3d cp = Eigen::Vector3d::Zero();
  Eigen::Vector2d cm = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    cp += points3d[i];
    cm += normalized[i];
  }
  cp /= n;
  cm /= n;
  double sp = 0.0, sm = 0.0;
  for (int i = 0; i < n; ++i) {
    sp += (points3d[i] - cp).norm();
    sm += (normalized[i] - cm).norm();
  }
  const double z = sm > 0.0 ? sp / sm : 1.0;
  RigidPose pose;
  pose.t = Eigen::Vector3d(cm.x() * z, cm.y() * z, z) - cp;
  return pose;
}

}  // namespace

std::vector<PoseResult> estimatePoseCandidates(std::span<const Eigen::Vector3d> points3d,
                                               std::span<const Eigen::Vector2d> points2d,
                                               const Eigen::Matrix3d& K, PoseMethod method,
                                               const std::optional<RigidPose>& seed,
                                               const PoseOptions& options) {
  std::vector<PoseResult> out;
  const std::size_t n = points3d.size();
  if (n < 4 || points2d.size() != n) return out;
  const Eigen::Matrix3d Kinv = K.inverse();
  std::vector<Eigen::Vector2d> normalized(n);
  for (std::size_t i = 0; i < n; ++i) {
    normalized[i] = (Kinv * points2d[i].homogeneous()).hnormalized();
  }
  std::vector<std::pair<RigidPose, int>> refined;  // pose, iterations
  switch (method) {
    case PoseMethod::Posit: {
      // POSIT's candidates (planar mirrors included).
      int its = 0;
      for (const auto& p : positCandidates(points3d, normalized, options, &its)) {
        refined.emplace_back(p, its);
      }
      break;
    }
    case PoseMethod::Pra: {
      // Without a seed PRA starts from POSIT (both planar branches) and the
      // weak-perspective guess, and keeps the fixed points of (4.41).
      std::vector<RigidPose> starts;
      if (seed) {
        starts.push_back(*seed);
      } else {
        starts = positCandidates(points3d, normalized, options, nullptr);
        starts.push_back(praStart(points3d, normalized));
      }
      for (const auto& st : starts) {
        int its = 0;
        refined.emplace_back(
            pra(points3d, normalized, st, options.max_pra_iterations, options.tolerance, &its), its);
      }
      break;
    }
    case PoseMethod::Lowe: {
      std::vector<RigidPose> starts;
      if (seed) starts.push_back(*seed);
      for (const auto& p : positCandidates(points3d, normalized, options, nullptr)) {
        starts.push_back(p);
      }
      for (const auto& st : starts) {
        int its = 0;
        const RigidPose p =
            lowe(points3d, points2d, K, st, options.max_iterations, options.tolerance, &its);
        refined.emplace_back(p, its);
        // A seed that already explains the image well is kept (previous-frame tracking).
        if (seed && reprojectionRms(points3d, points2d, K, p) < 2.0 * options.pixel_sigma) break;
      }
      // POSIT can stall on strong perspective (a robot 0.3 m away): when no
      // start fits, refine PRA's solution from the weak-perspective guess.
      double best = std::numeric_limits<double>::infinity();
      for (const auto& r : refined)
        best = std::min(best, reprojectionRms(points3d, points2d, K, r.first));
      if (!(best < 2.0 * options.pixel_sigma)) {
        const RigidPose p0 = pra(points3d, normalized, praStart(points3d, normalized),
                                 options.max_pra_iterations, 1e-9, nullptr);
        int its = 0;
        refined.emplace_back(
            lowe(points3d, points2d, K, p0, options.max_iterations, options.tolerance, &its), its);
      }
      break;
    }
  }
  for (const auto& [pose, its] : refined) {
    PoseResult r;
    r.method = method;
    r.pose = pose;
    r.iterations = its;
    r.reproj_rms = reprojectionRms(points3d, points2d, K, pose);
    r.valid = std::isfinite(r.reproj_rms) && pose.R.allFinite() && pose.t.allFinite();
    if (!r.valid) continue;
    // Drop duplicates (several starts reaching the same optimum).
    bool dup = false;
    for (const auto& o : out) {
      if ((o.pose.R - pose.R).norm() < 1e-6 &&
          (o.pose.t - pose.t).norm() < 1e-6 * (1 + pose.t.norm())) {
        dup = true;
      }
    }
    if (dup) continue;
    r.covariance = fitCovariance(points3d, K, pose, r.reproj_rms, options.pixel_sigma);
    out.push_back(r);
  }
  std::stable_sort(out.begin(), out.end(), [](const PoseResult& a, const PoseResult& b) {
    return a.reproj_rms < b.reproj_rms;
  });
  return out;
}

PoseResult estimatePose(std::span<const Eigen::Vector3d> points3d,
                        std::span<const Eigen::Vector2d> points2d, const Eigen::Matrix3d& K,
                        PoseMethod method, const std::optional<RigidPose>& seed,
                        const PoseOptions& options) {
  auto c = estimatePoseCandidates(points3d, points2d, K, method, seed, options);
  if (c.empty()) {
    PoseResult invalid;
    invalid.method = method;
    return invalid;
  }
  return c.front();
}

}  // namespace visform::vision

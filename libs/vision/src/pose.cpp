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
                             std::span<const Eigen::Vector2d> normalized, int maxIterations,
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
  for (; it < maxIterations; ++it) {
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

RigidPose pra(std::span<const Eigen::Vector3d> points3d,
              std::span<const Eigen::Vector2d> normalized, const RigidPose& initial,
              int maxIterations, double tolerance, int* iterations) {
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
  for (; it < maxIterations; ++it) {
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
               const Eigen::Matrix3d& K, const RigidPose& initial, int maxIterations,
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
  for (int it = 0; it < maxIterations && std::isfinite(sse); ++it) {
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
          it = maxIterations;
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
      posit(points3d, normalized, options.maxIterations, options.tolerance, iterations);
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
                                          double rms, double pixelSigma) {
  const int n = static_cast<int>(points3d.size());
  const Eigen::MatrixXd J = projectionJacobian(points3d, K, pose);
  double sigma2 = pixelSigma * pixelSigma;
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
            pra(points3d, normalized, st, options.maxPraIterations, options.tolerance, &its), its);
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
            lowe(points3d, points2d, K, st, options.maxIterations, options.tolerance, &its);
        refined.emplace_back(p, its);
        // A seed that already explains the image well is kept (previous-frame tracking).
        if (seed && reprojectionRms(points3d, points2d, K, p) < 2.0 * options.pixelSigma) break;
      }
      // POSIT can stall on strong perspective (a robot 0.3 m away): when no
      // start fits, refine PRA's solution from the weak-perspective guess.
      double best = std::numeric_limits<double>::infinity();
      for (const auto& r : refined)
        best = std::min(best, reprojectionRms(points3d, points2d, K, r.first));
      if (!(best < 2.0 * options.pixelSigma)) {
        const RigidPose p0 = pra(points3d, normalized, praStart(points3d, normalized),
                                 options.maxPraIterations, 1e-9, nullptr);
        int its = 0;
        refined.emplace_back(
            lowe(points3d, points2d, K, p0, options.maxIterations, options.tolerance, &its), its);
      }
      break;
    }
  }
  for (const auto& [pose, its] : refined) {
    PoseResult r;
    r.method = method;
    r.pose = pose;
    r.iterations = its;
    r.reprojRms = reprojectionRms(points3d, points2d, K, pose);
    r.valid = std::isfinite(r.reprojRms) && pose.R.allFinite() && pose.t.allFinite();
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
    r.covariance = fitCovariance(points3d, K, pose, r.reprojRms, options.pixelSigma);
    out.push_back(r);
  }
  std::stable_sort(out.begin(), out.end(), [](const PoseResult& a, const PoseResult& b) {
    return a.reprojRms < b.reprojRms;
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

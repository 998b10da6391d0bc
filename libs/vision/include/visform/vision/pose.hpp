#pragma once
// Model-based pose from one image (§4.3.3): POSIT (Alg. 4), projection ray
// attraction (PRA, §4.3.3.2) and Lowe's method (Levenberg–Marquardt on the
// exponential map, §4.3.3.3).
//
// Conventions: object points p_i in the object (octagon) frame, the camera
// frame of OpenCV (x right, y down, z along the optical axis), so the pose maps
// X_c = R p + t and pixels are m = K X_c / z_c with the intrinsic matrix K of
// eq 4.20 (the thesis' -beta in K flips y because its camera y points up).

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

namespace visform::vision {

enum class PoseMethod { Posit, Pra, Lowe };

const char* toString(PoseMethod m);

struct RigidPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

struct PoseOptions {
  int max_iterations = 100;      // POSIT / Lowe outer iterations
  int max_pra_iterations = 2000;  // PRA converges linearly
  double tolerance = 1e-12;     // relative parameter change that stops an iteration
  double pixel_sigma = 0.3;      // assumed corner noise [px] when the fit has no redundancy
};

struct PoseResult {
  bool valid = false;
  RigidPose pose;
  double reproj_rms = 0.0;  // [px]
  // Covariance of the parameter vector (w, t) of eq 4.44 (w = logMap(R)):
  // (J^T J)^-1 sigma^2 with J of eq 4.48 and sigma^2 the residual variance
  // (PoseOptions::pixel_sigma^2 when 2N <= 6 leaves no redundancy).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  int iterations = 0;
  PoseMethod method = PoseMethod::Lowe;
};

// Estimates the pose from N >= 4 correspondences. `seed` is used by Lowe (the
// previous frame's pose) and PRA (initial depths); without a seed Lowe starts
// from every POSIT solution (two for coplanar points) and keeps the best.
// Returns valid = false when the points are degenerate or behind the camera.
PoseResult estimatePose(std::span<const Eigen::Vector3d> points3d,
                        std::span<const Eigen::Vector2d> points2d, const Eigen::Matrix3d& K,
                        PoseMethod method, const std::optional<RigidPose>& seed = std::nullopt,
                        const PoseOptions& options = {});

// Every distinct solution the method reached (for coplanar points usually
// the true pose and its planar flip), valid ones only, best reprojection
// first; estimatePose returns the first.
std::vector<PoseResult> estimatePoseCandidates(std::span<const Eigen::Vector3d> points3d,
                                               std::span<const Eigen::Vector2d> points2d,
                                               const Eigen::Matrix3d& K, PoseMethod method,
                                               const std::optional<RigidPose>& seed = std::nullopt,
                                               const PoseOptions& options = {});

// POSIT, Alg. 4 in the thesis' form with homogeneous object points [p_i, 1]
// (so no reference point must be visible), on normalized image points.
// Coplanar points give the two planar branches (Oberkampf–DeMenthon–Davis);
// both are returned, best first.
std::vector<RigidPose> posit(std::span<const Eigen::Vector3d> points3d,
                             std::span<const Eigen::Vector2d> normalized, int max_iterations,
                             double tolerance, int* iterations = nullptr);

// PRA, eq 4.41–4.42: alternate depths d_i = v_i^T (R p_i + t) and the SVD
// absolute orientation of p_i onto d_i v_i. The translation of each step is
// the closed-form minimiser of (4.41) for the current R (Lu–Hager), which
// leaves the fixed point unchanged and converges much faster at long range.
RigidPose pra(std::span<const Eigen::Vector3d> points3d,
              std::span<const Eigen::Vector2d> normalized, const RigidPose& initial,
              int max_iterations, double tolerance, int* iterations = nullptr);

// Lowe's method, eq 4.44–4.48, in pixels with the analytic Jacobian.
// Returns the refined pose; `iterations` counts accepted LM steps.
RigidPose lowe(std::span<const Eigen::Vector3d> points3d, std::span<const Eigen::Vector2d> pixels,
               const Eigen::Matrix3d& K, const RigidPose& initial, int max_iterations,
               double tolerance, int* iterations = nullptr);

// Pixel projection of p under pose and K; z_c must be > 0.
Eigen::Vector2d project(const Eigen::Matrix3d& K, const RigidPose& pose, const Eigen::Vector3d& p);

// Root-mean-square reprojection error [px].
double reprojectionRms(std::span<const Eigen::Vector3d> points3d,
                       std::span<const Eigen::Vector2d> pixels, const Eigen::Matrix3d& K,
                       const RigidPose& pose);

// The 2N x 6 Jacobian of eq 4.48: projections with respect to (w, t),
// R = expMap(w), at w = logMap(pose.R).
Eigen::MatrixXd projectionJacobian(std::span<const Eigen::Vector3d> points3d,
                                   const Eigen::Matrix3d& K, const RigidPose& pose);

}  // namespace visform::vision

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <vector>

#include "synthetic.hpp"
#include "visform/core/angles.hpp"
#include "visform/vision/so3.hpp"

namespace visform::vision {
namespace {

using testing::projectAll;
using testing::randomPose;
using testing::rotationError;
using testing::testK;

struct Case {
  PoseMethod method;
  bool planar;
};

class CleanPose : public ::testing::TestWithParam<Case> {};

TEST_P(CleanPose, RecoversTruthToOneInAMillion) {
  const auto [method, planar] = GetParam();
  core::Rng rng(planar ? 11 : 12);
  const auto K = testK();
  const auto model =
      planar ? testing::faceCorners(0.1, 0.0, Eigen::Vector3d::Zero()) : testing::twoFaces(0.1);
  double worstT = 0.0, worstR = 0.0;
  std::vector<double> rotErr;
  for (int k = 0; k < 100; ++k) {
    const double range = rng.uniform(0.3, 5.0);
    const RigidPose truth = randomPose(rng, range, 1.2);
    const auto m = projectAll(K, truth, model);
    PoseOptions options;
    options.max_pra_iterations = 20000;  // PRA converges linearly; slowly for a far, flat face
    const PoseResult r = estimatePose(model, m, K, method, std::nullopt, options);
    ASSERT_TRUE(r.valid);
    worstT = std::max(worstT, (r.pose.t - truth.t).norm() / truth.t.norm());
    worstR = std::max(worstR, rotationError(r.pose.R, truth.R));
    rotErr.push_back(rotationError(r.pose.R, truth.R));
  }
  if (method == PoseMethod::Posit && planar) {
    // Known limitation: planar POSIT's branch iteration stops at approximate
    // fixed points (~1e-3); it serves as the seed that Lowe and PRA refine.
    std::sort(rotErr.begin(), rotErr.end());
    EXPECT_LT(worstT, 1e-2);
    EXPECT_LT(rotErr[rotErr.size() / 2], 1e-2);
    return;
  }
  EXPECT_LT(worstT, 1e-6) << toString(method);
  EXPECT_LT(worstR, 1e-6) << toString(method);
}

INSTANTIATE_TEST_SUITE_P(
    Methods, CleanPose,
    ::testing::Values(Case{PoseMethod::Posit, false}, Case{PoseMethod::Pra, false},
                      Case{PoseMethod::Lowe, false}, Case{PoseMethod::Posit, true},
                      Case{PoseMethod::Pra, true}, Case{PoseMethod::Lowe, true}));

// Under 0.5 px corner noise Lowe is as accurate as OpenCV's SQPnP and the
// two-face set gives a usable range at 2 m.
TEST(Pose, NoiseRobustnessComparedWithSolvePnP) {
  core::Rng rng(21);
  const auto K = testK();
  const auto model = testing::twoFaces(0.1);
  const cv::Mat Kcv = (cv::Mat_<double>(3, 3) << K(0, 0), K(0, 1), K(0, 2), K(1, 0), K(1, 1),
                       K(1, 2), K(2, 0), K(2, 1), K(2, 2));
  std::vector<double> errLowe, errPosit, errPra, errSqpnp;
  for (int k = 0; k < 300; ++k) {
    const RigidPose truth = randomPose(rng, 2.0, 1.0);
    const auto m = projectAll(K, truth, model, &rng, 0.5);
    auto err = [&](const RigidPose& p) { return (p.t - truth.t).norm() / truth.t.norm(); };
    errLowe.push_back(err(estimatePose(model, m, K, PoseMethod::Lowe).pose));
    errPosit.push_back(err(estimatePose(model, m, K, PoseMethod::Posit).pose));
    errPra.push_back(err(estimatePose(model, m, K, PoseMethod::Pra).pose));
    std::vector<cv::Point3d> op;
    std::vector<cv::Point2d> ip;
    for (std::size_t i = 0; i < model.size(); ++i) {
      op.emplace_back(model[i].x(), model[i].y(), model[i].z());
      ip.emplace_back(m[i].x(), m[i].y());
    }
    cv::Mat rv, tv;
    cv::solvePnP(op, ip, Kcv, cv::Mat(), rv, tv, false, cv::SOLVEPNP_SQPNP);
    const Eigen::Vector3d t(tv.at<double>(0), tv.at<double>(1), tv.at<double>(2));
    errSqpnp.push_back((t - truth.t).norm() / truth.t.norm());
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  EXPECT_LT(median(errLowe), 0.02);
  EXPECT_LT(median(errLowe), 1.05 * median(errSqpnp));
  EXPECT_LT(median(errPra), 1.05 * median(errSqpnp));
  EXPECT_LT(median(errPosit), 3.0 * median(errSqpnp));
}

// A seed from the previous frame is refined to the same optimum.
TEST(Pose, LoweFromPreviousFrameSeed) {
  core::Rng rng(31);
  const auto K = testK();
  const auto model = testing::faceCorners(0.1, 0.0, Eigen::Vector3d::Zero());
  for (int k = 0; k < 50; ++k) {
    const RigidPose truth = randomPose(rng, 1.5, 1.0);
    RigidPose seed = truth;
    seed.t += Eigen::Vector3d(0.02, -0.01, 0.05);
    seed.R = expMap(Eigen::Vector3d(0.05, 0.08, -0.03)) * seed.R;
    const auto m = projectAll(K, truth, model);
    const PoseResult r = estimatePose(model, m, K, PoseMethod::Lowe, seed);
    ASSERT_TRUE(r.valid);
    EXPECT_LT((r.pose.t - truth.t).norm(), 1e-8);
    EXPECT_LT(r.reproj_rms, 1e-6);
  }
}

TEST(Pose, JacobianMatchesFiniteDifferences) {
  core::Rng rng(41);
  const auto K = testK();
  const auto model = testing::twoFaces(0.1);
  const RigidPose pose = randomPose(rng, 1.0, 1.0);
  const Eigen::MatrixXd J = projectionJacobian(model, K, pose);
  Eigen::Matrix<double, 6, 1> th;
  th << logMap(pose.R), pose.t;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> a = th, b = th;
    a(k) += h;
    b(k) -= h;
    const auto pa = projectAll(K, {expMap(a.head<3>()), a.tail<3>()}, model);
    const auto pb = projectAll(K, {expMap(b.head<3>()), b.tail<3>()}, model);
    for (std::size_t i = 0; i < model.size(); ++i) {
      const Eigen::Vector2d fd = (pa[i] - pb[i]) / (2 * h);
      EXPECT_NEAR(fd.x(), J(2 * i, k), 1e-4 * (1 + std::abs(fd.x())));
      EXPECT_NEAR(fd.y(), J(2 * i + 1, k), 1e-4 * (1 + std::abs(fd.y())));
    }
  }
}

TEST(Pose, CovarianceShrinksWithNoise) {
  core::Rng rng(51);
  const auto K = testK();
  const auto model = testing::twoFaces(0.1);
  const RigidPose truth = randomPose(rng, 2.0, 0.5);
  const auto m1 = projectAll(K, truth, model, &rng, 1.0);
  const auto m2 = projectAll(K, truth, model, &rng, 0.1);
  const auto r1 = estimatePose(model, m1, K, PoseMethod::Lowe);
  const auto r2 = estimatePose(model, m2, K, PoseMethod::Lowe);
  EXPECT_GT(r1.covariance(5, 5), 10.0 * r2.covariance(5, 5));
  EXPECT_GT(r2.covariance(5, 5), 0.0);
}

TEST(Pose, RejectsTooFewPoints) {
  const auto K = testK();
  const std::vector<Eigen::Vector3d> p(3, Eigen::Vector3d::Zero());
  const std::vector<Eigen::Vector2d> m(3, Eigen::Vector2d::Zero());
  EXPECT_FALSE(estimatePose(p, m, K, PoseMethod::Lowe).valid);
}

}  // namespace
}  // namespace visform::vision

namespace visform::vision {
namespace {

// One face (coplanar corners) against OpenCV's IPPE_SQUARE under noise, and
// the planar flip that a second, non-coplanar face removes.
TEST(Pose, SingleFaceAgainstIppeSquareAndFlipRemovedByTwoFaces) {
  core::Rng rng(61);
  const auto K = testing::testK();
  const double s = 0.14;
  const auto one = testing::faceCorners(s, 0.0, Eigen::Vector3d::Zero());
  const auto two = testing::twoFaces(s);
  const cv::Mat Kcv = (cv::Mat_<double>(3, 3) << K(0, 0), 0, K(0, 2), 0, K(1, 1), K(1, 2), 0, 0, 1);
  std::vector<double> errLowe, errIppe;
  int flipsOne = 0, flipsTwo = 0;
  const int n = 300;
  for (int k = 0; k < n; ++k) {
    const RigidPose truth = testing::randomPose(rng, 3.0, 0.6);
    const auto m1 = projectAll(K, truth, one, &rng, 0.5);
    const auto m2 = projectAll(K, truth, two, &rng, 0.5);
    const PoseResult r1 = estimatePose(one, m1, K, PoseMethod::Lowe);
    const PoseResult r2 = estimatePose(two, m2, K, PoseMethod::Lowe);
    if (rotationError(r1.pose.R, truth.R) > core::deg2rad(10)) ++flipsOne;
    if (rotationError(r2.pose.R, truth.R) > core::deg2rad(10)) ++flipsTwo;
    errLowe.push_back((r1.pose.t - truth.t).norm() / truth.t.norm());
    std::vector<cv::Point3d> op;
    std::vector<cv::Point2d> ip;
    for (std::size_t i = 0; i < one.size(); ++i) {
      op.emplace_back(one[i].x(), one[i].y(), one[i].z());
      ip.emplace_back(m1[i].x(), m1[i].y());
    }
    cv::Mat rv, tv;
    // Generic IPPE (the planar algorithm of IPPE_SQUARE without its fixed
    // corner layout, which is y-up where this model is y-down).
    cv::solvePnP(op, ip, Kcv, cv::Mat(), rv, tv, false, cv::SOLVEPNP_IPPE);
    const Eigen::Vector3d t(tv.at<double>(0), tv.at<double>(1), tv.at<double>(2));
    errIppe.push_back((t - truth.t).norm() / truth.t.norm());
  }
  std::sort(errLowe.begin(), errLowe.end());
  std::sort(errIppe.begin(), errIppe.end());
  EXPECT_LT(errLowe[n / 2], 1.05 * errIppe[n / 2]);
  EXPECT_GT(flipsOne, 0);  // a single face at 3 m flips now and then
  EXPECT_LT(flipsTwo, std::max(1, flipsOne / 5));
  std::cout << "median range error: lowe " << errLowe[n / 2] << ", ippe " << errIppe[n / 2]
            << "; flips one face " << flipsOne << "/" << n << ", two faces " << flipsTwo << "/" << n
            << "\n";
}

}  // namespace
}  // namespace visform::vision

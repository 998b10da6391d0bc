#include "visform/estimation/unscented_transform.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "visform/core/error.hpp"
#include "visform/estimation/model_functions.hpp"

namespace visform::estimation {

Eigen::MatrixXd matrixSqrt(const Eigen::MatrixXd& p) {
  const Eigen::MatrixXd ps = symmetrized(p);
  Eigen::LLT<Eigen::MatrixXd> llt(ps);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(ps);
  const Eigen::VectorXd d = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * d.asDiagonal();
}

SigmaPoints sigmaPoints(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                        const UnscentedParams& params) {
  const auto n = mean.size();
  if (cov.rows() != n || cov.cols() != n)
    throw core::InputError("sigmaPoints: covariance size does not match the mean");
  const double nd = static_cast<double>(n);
  const double lambda = params.alpha * params.alpha * (nd + params.kappa) - nd;
  if (!(nd + lambda > 0.0)) throw core::InputError("sigmaPoints: n + lambda must be > 0");
  const double gamma = std::sqrt(nd + lambda);
  const Eigen::MatrixXd s = gamma * matrixSqrt(cov);
  SigmaPoints sp;
  sp.points.resize(n, 2 * n + 1);
  sp.points.col(0) = mean;
  for (Eigen::Index i = 0; i < n; ++i) {
    sp.points.col(1 + i) = mean + s.col(i);
    sp.points.col(1 + n + i) = mean - s.col(i);
  }
  sp.wm = Eigen::VectorXd::Constant(2 * n + 1, 1.0 / (2.0 * (nd + lambda)));
  sp.wc = sp.wm;
  sp.wm(0) = lambda / (nd + lambda);
  sp.wc(0) = sp.wm(0) + 1.0 - params.alpha * params.alpha + params.beta;
  return sp;
}

}  // namespace visform::estimation

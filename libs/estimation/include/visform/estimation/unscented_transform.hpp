#pragma once
// The unscented transform (§3.3): 2n+1 sigma points and their weights.
//
// Notation. The thesis writes the scaling as κ = α²(n+λ) − n with weights
// W0m = κ/(n+κ), W0c = κ/(n+κ) + 1 − α² + β ("a" in the print is 1),
// Wi = 1/(2(n+κ)) and γ = √(n+κ): its κ is the usual λ and its λ the usual κ
// (λ "0 or 3−n"). Here, as in Wan & van der Merwe [141]:
//   λ = α²(n + κ) − n,  γ = √(n + λ),
//   W0m = λ/(n+λ),  W0c = W0m + 1 − α² + β,  Wi = 1/(2(n+λ)).

#include <Eigen/Core>

namespace visform::estimation {

struct UnscentedParams {
  double alpha = 1.0;  // spread of the points (0 < α ≤ 1)
  double beta = 2.0;   // prior knowledge of the distribution (2: Gaussian)
  double kappa = 0.0;  // secondary scaling (0 or 3 − n)
};

struct SigmaPoints {
  Eigen::MatrixXd points;  // n × (2n+1); column 0 is the mean
  Eigen::VectorXd wm;      // mean weights
  Eigen::VectorXd wc;      // covariance weights
};

// Sigma points of N(mean, cov). cov is symmetrised; if it is not positive
// definite its negative eigenvalues are clipped to zero for the square root.
SigmaPoints sigmaPoints(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                        const UnscentedParams& params);

// A square root S with S Sᵀ = P (Cholesky, or eigen-decomposition if P is only PSD).
Eigen::MatrixXd matrixSqrt(const Eigen::MatrixXd& p);

}  // namespace visform::estimation

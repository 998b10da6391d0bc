#pragma once
// Model function types shared by the filters, and the defaults they use.
// Models are plain callables (std::function); filters hold no global state.

#include <Eigen/Core>
#include <functional>

namespace visform::estimation {

// Discrete transition x_{k+1} = f(x_k, u_k) (eq 3.1, noise additive).
using TransitionFn =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const Eigen::VectorXd& u)>;
// Measurement y_k = h(x_k, u_k). Include the noise mean n̄ = E[n] in h when
// the measurement noise is biased (Alg. 1: h(x̂⁻, n̄)).
using MeasurementFn =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const Eigen::VectorXd& u)>;
// ∂f/∂x or ∂h/∂x at (x, u).
using JacobianFn =
    std::function<Eigen::MatrixXd(const Eigen::VectorXd& x, const Eigen::VectorXd& u)>;
// a − b on the manifold of the vector (e.g. angle components wrapped to (−π, π]).
// Empty = plain subtraction.
using ResidualFn =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& a, const Eigen::VectorXd& b)>;
// Brings a vector back to its canonical range (e.g. wraps angles). Empty = identity.
using NormalizeFn = std::function<Eigen::VectorXd(const Eigen::VectorXd& x)>;

inline Eigen::VectorXd residual(const ResidualFn& r, const Eigen::VectorXd& a,
                                const Eigen::VectorXd& b) {
  return r ? r(a, b) : Eigen::VectorXd(a - b);
}

inline Eigen::VectorXd normalized(const NormalizeFn& n, const Eigen::VectorXd& x) {
  return n ? n(x) : x;
}

// Central finite-difference Jacobian of g at x (columns = ∂g/∂x_j).
Eigen::MatrixXd numericJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& g,
                                const Eigen::VectorXd& x, double rel_step = 1e-6);

// (P + Pᵀ)/2.
inline Eigen::MatrixXd symmetrized(const Eigen::MatrixXd& p) { return 0.5 * (p + p.transpose()); }

}  // namespace visform::estimation

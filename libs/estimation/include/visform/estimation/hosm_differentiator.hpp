#pragma once
// Levant's higher-order sliding-mode (HOSM) differentiator of order n (§3.6,
// eq 3.20): estimates f0, f0', .., f0^(n) of a signal f = f0 + noise whose
// (n+1)-th derivative is bounded by L.
//   v_0 = −λ_0 |z_0 − f|^{n/(n+1)} sign(z_0 − f) + z_1,          ż_0 = v_0
//   v_i = −λ_i |z_i − v_{i−1}|^{(n−i)/(n−i+1)} sign(z_i − v_{i−1}) + z_{i+1}, ż_i = v_i
//   ż_n = −λ_n sign(z_n − v_{n−1})
// Exact after a finite transient without noise (Theorem 3.6.1); with noise
// |f − f0| ≤ η, |z_i − f0^(i)| ≤ μ_i η^{(n−i+1)/(n+1)} (Theorem 3.6.2).
// Order 1 is eq 3.21 ((λ0, λ1) = (2.8, 0.75) in §3.6.1); order 2 is eq 3.22
// ((7.5, 5.0, 1.5)), whose print has "+ x̂1", "+ x̂2" for + x̂2, + x̂3 and
// λ0, λ2, λ3 for λ0, λ1, λ2.
// Discrete time: explicit Euler between samples with the previous sample held,
// as in Levant's sampled differentiator (accuracy ~ μ_i τ^{n−i+1} for sample
// step τ). After update(dt, f_k), z() is the estimate at the time of f_k (it
// uses samples up to f_{k−1}); v() is evaluated at (z, f_k), so v_0 also uses f_k.

#include <Eigen/Core>
#include <vector>

namespace visform::estimation {

class HosmDifferentiator {
 public:
  // λ_0..λ_n; n = lambda.size() − 1 ≥ 1.
  explicit HosmDifferentiator(std::vector<double> lambda);
  // Levant's gains for a Lipschitz constant L of f^(n) (n = 1..5):
  // λ_i = λ̃_i L^{1/(n−i+1)} with λ̃ = (1.1, 1.5, 2, 3, 5, 8) read from the end
  // (Levant 2003; n = 1: λ0 = 1.5 √L, λ1 = 1.1 L).
  static HosmDifferentiator forLipschitz(int n, double L);

  int order() const { return n_; }
  const std::vector<double>& lambda() const { return lambda_; }

  // z_0 = f, higher derivatives = 0 (or given, size n).
  void reset(double f);
  void reset(double f, const Eigen::VectorXd& derivatives);
  bool initialized() const { return initialized_; }

  // A new sample f taken dt > 0 after the previous one. An uninitialised
  // differentiator is reset to f instead.
  void update(double dt, double f);

  double value() const { return z_(0); }  // z_0 ≈ f0
  double derivative(int i) const;         // z_i ≈ f0^(i), 0 ≤ i ≤ n
  const Eigen::VectorXd& z() const { return z_; }
  const Eigen::VectorXd& v() const { return v_; }  // v_0..v_{n−1} at (z, last f)

 private:
  void computeRates(double f);

  int n_;
  std::vector<double> lambda_;
  Eigen::VectorXd z_;
  Eigen::VectorXd v_;
  double zn_dot_ = 0.0;
  bool initialized_ = false;
};

}  // namespace visform::estimation

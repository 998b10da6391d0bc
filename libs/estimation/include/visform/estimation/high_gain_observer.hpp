#pragma once
// High-gain observer (HGO) of relative degree r for m independent output
// channels (§3.5, eq 3.18; §5.3.3, eq 5.44), run as a sampled-data observer.
//
// Continuous observer, per channel with x̂ = (x̂_1 .. x̂_r) = (y, y', .., y^(r-1)):
//   dx̂_i/dt = x̂_{i+1} + (α_i / ε^i) (y − x̂_1),   i < r
//   dx̂_r/dt = φ0      + (α_r / ε^r) (y − x̂_1)               (eq 3.18, 5.44)
// with s^r + α_1 s^(r-1) + .. + α_r Hurwitz. The printed eq 3.18 has α_1/ε² in
// the second row; the gain of row i is α_i/ε^i (α_2/ε² for r = 2, as in 5.44).
//
// Discretisation (why it is stable for every ε > 0 and every period h):
// between measurements the observer integrates its own model exactly,
//   x̂ ← Φ(h) x̂ + Γ(h) φ0,   Φ = e^{A h} (chain of integrators), Γ = ∫ e^{As} B ds,
// with φ0 held over the step ("predict"). A measurement y taken h after the
// previous one is fused by x̂ ← x̂ + L(h) (y − x̂_1) ("correct"). The estimation
// error of an exact chain of integrators then obeys e⁺ = (I − L C) Φ(h) e.
// L(h) is chosen so that the eigenvalues of (I − L C) Φ(h) are exactly
// z_i = exp(p_i h / ε), where p_i are the roots of the Hurwitz polynomial: the
// samples of the continuous error modes e^{p_i t / ε}. Since Re p_i < 0,
// |z_i| < 1 for every ε > 0 and h > 0 — the sampled observer is stable at any
// rate, and as h/ε → ∞ it tends to a dead-beat (finite-difference) observer
// instead of blowing up as a forward-Euler HGO does (Euler needs
// |1 + h p_i/ε| < 1 for all i: h < 2ε for α = (2, 1)). As h → 0, L(h)/h → H = (α_1/ε, .., α_r/ε^r):
// the continuous HGO. L is computed by Ackermann's formula in coordinates scaled by h^(i-1), where
// Φ and the observability matrix do not depend on h (well conditioned).
//
// Continuous-measurement mode: calling step(dt, y) (predict + correct) at every
// plant integration sub-step reproduces the continuous HGO of the thesis (e.g.
// ε = 0.001 with 0.1 ms sub-steps). With held camera samples use one correct()
// per new sample and choose ε for that period (ε ≈ h gives z = e^{-1}).
//
// Peaking (§3.5, Remark 5.3.4): estimate() saturates the estimated derivatives
// (orders 1..r-1) at configurable bounds; the internal state is not clipped.

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace visform::estimation {

struct HighGainObserverConfig {
  std::vector<double> alpha = {2.0, 1.0};  // α_1..α_r, r = alpha.size() ≥ 1
  double eps = 0.01;                       // ε > 0
  int channels = 1;                        // m ≥ 1
  // Bound on |estimated k-th derivative|, k = 1..r-1: one value for all orders,
  // or r-1 values (one per order). Empty = no saturation.
  std::vector<double> saturation = {};
};

class HighGainObserver {
 public:
  explicit HighGainObserver(const HighGainObserverConfig& cfg);
  // Convenience: r = alpha.size(), all derivatives saturated at `saturation`.
  HighGainObserver(std::vector<double> alpha, double eps, int channels = 1,
                   double saturation = std::numeric_limits<double>::infinity());

  int order() const { return r_; }     // r
  int channels() const { return m_; }  // m
  double eps() const { return eps_; }
  bool initialized() const { return initialized_; }

  // Initialise on the first or a reacquired measurement: x̂_1 = y, derivatives
  // = `derivatives` (m × (r-1), default zero). Clears the time since the last
  // measurement.
  void reset(const Eigen::VectorXd& y);
  void reset(const Eigen::VectorXd& y, const Eigen::MatrixXd& derivatives);

  // Integrates the observer model over dt ≥ 0 with a known input on the highest
  // derivative (φ0 of eq 3.17/5.44, one per channel), held over dt.
  void predict(double dt);
  void predict(double dt, const Eigen::VectorXd& input);

  // Fuses a measurement taken now (after the predicts since the last one).
  // On an uninitialised observer this is reset(y). With no time elapsed since
  // the last measurement it does nothing.
  void correct(const Eigen::VectorXd& y);

  // predict(dt, input) then correct(y): one sub-step of the continuous mode,
  // or one sample period.
  void step(double dt, const Eigen::VectorXd& y);
  void step(double dt, const Eigen::VectorXd& y, const Eigen::VectorXd& input);

  // m × r: column k is the k-th derivative estimate (column 0 = filtered y),
  // columns ≥ 1 saturated against peaking.
  Eigen::MatrixXd estimate() const;
  Eigen::VectorXd derivative(int k) const;                   // column k of estimate()
  const Eigen::MatrixXd& rawEstimate() const { return x_; }  // unsaturated state
  double timeSinceMeasurement() const { return elapsed_; }

  // α_i/ε^i (continuous gains) and L(h) (sampled gains), each of length r.
  Eigen::VectorXd continuousGain() const;
  Eigen::VectorXd sampledGain(double h) const;
  // e^{A h} of one channel (r × r) — with sampledGain, the error matrix of
  // the sampled observer is (I − L(h) e_1ᵀ) transition(h).
  Eigen::MatrixXd transition(double h) const;

 private:
  int r_;
  int m_;
  double eps_;
  std::vector<double> alpha_;
  Eigen::VectorXd sat_;     // per order 0..r-1 (order 0: +inf)
  Eigen::VectorXcd poles_;  // roots p_i of the Hurwitz polynomial (ε = 1)
  Eigen::MatrixXd x_;       // m × r
  bool initialized_ = false;
  double elapsed_ = 0.0;
  double cached_h_ = -1.0;
  Eigen::VectorXd cached_gain_;
};

}  // namespace visform::estimation

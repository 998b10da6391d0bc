#pragma once
// The string-stable reference of a leader–follower spec (law option `string`).
//
// Why the thesis' spec amplifies down a chain. Linearise a chain about
// straight motion at speed v: robot k has lateral offset y_k and heading
// theta_k (small). The spec (ell_d, alpha_d) of its follower k+1 puts the
// follower's camera at zeta = theta_k + alpha_d from the leader (eq 5.1, 5.2),
// whose lateral offset is
//   y_c* = y_k − L theta_k + const,   L = ell_d cos alpha_d (the lever arm).
// The camera, d ahead of the axle, tows the axle like a trailer:
// y_{k+1}' = v theta_{k+1}, y_c = y_{k+1} + d theta_{k+1}, so
//   Y_{k+1} = Y_c / (1 + tau_d s),  tau_d = d / v,   and theta = s Y / v.
// A law that tracks its reference exactly (PSFB; OFB nearly) then gives each
// link the transfer function
//   G(s) = Y_{k+1} / Y_k = (1 − a s) / (1 + tau_d s),   a = L / v,
// |G(jw)|^2 = (1 + a^2 w^2) / (1 + tau_d^2 w^2) > 1 at every w > 0 (a > tau_d),
// tending to a / tau_d at high frequency: 10.4 for the bench's chains (ell 1.2
// m at 30 deg, d = 0.1 m, v = 0.5 m/s). A heading wobble of the leader moves
// its follower's reference sideways by L times the wobble, the follower must
// turn by more than the leader to get there, and so on down the chain. The
// tracking loop cannot fix that (it multiplies G by its own closed loop, at
// best 1); the spec's geometry must. The spec errors propagate by the same G.
//
// The fix: measure alpha against a filtered leader heading thetabar = H(s)
// theta_k instead of theta_k itself: G(s) = (1 − a s H(s)) / (1 + tau_d s).
// * First order, H = 1 / (1 + T s): G = (1 + (T − a) s) / ((1 + T s)(1 + tau_d s)),
//   |G| <= 1 at all w for T >= (a^2 − tau_d^2) / (2 a) ≈ a / 2. But on a circle
//   (theta_k = w t) it lags by w T: a steady alpha error w T, which at 0.1
//   rad/s and T = a = 2 s is 0.2 rad.
// * Second order, H = (1 + (T + Tw) s) / ((1 + T s)(1 + Tw s)): no lag on a
//   ramp, so no error on a circle. Realised as a tracking loop on the heading,
//     thetabar' = omegabar + k1 (theta − thetabar),   omegabar' = k2 (theta − thetabar),
//     k1 = 1/T + 1/Tw,  k2 = 1 / (T Tw),
//   whose omegabar is an estimate of the leader's turn rate (the §4.5
//   quantity, here from the follower's own camera and odometry). A filter
//   without lag on ramps cannot keep |G| <= 1 at every frequency (H = 1 + O(s^2)
//   makes |G|^2 = 1 + (a^2 − tau_d^2) w^2 + O(w^4)), but the excess is small
//   and at low frequency: with T = a, Tw = 3a (the defaults) the peak of |G|
//   is 1.010 at w a = 0.22 (a 60 s period at the bench's a), d = 0 or not,
//   against the rigid spec's 10 at high frequency; the high-frequency gain
//   falls to |1 − a (1/T + 1/Tw)| = 1/3 (d = 0) or below. (Tw = 2a: 1.023;
//   T = a/2: 1.2 and more, the lever arm's gain comes back.)
// The price: while the leader's turn rate changes the follower keeps a
// deliberate alpha error delta = theta − thetabar = (1 − H) theta:
//   delta -> T Tw w' for a steady change w' of the turn rate,
//   peak T Tw dw (e^{−t*/Tw} − e^{−t*/T}) / (Tw − T) = 0.58 a dw after a
//   step dw (t* = ln(Tw / T) T Tw / (Tw − T)).
// The time constants scale with a = |L| / max(|v|, v_floor), the follower's
// own speed from odometry: a faster formation needs less filtering.
//
// The same holds along the chain, on ell: a law that regulates only the
// relative distance (any PD on e, with or without the leader's velocity)
// gives X_{k+1} = C(s) / (s^2 + C(s)) X_k with C = 2 K s + K^2 (+ the tanh
// slope beta / eps0), whose gain exceeds 1 below sqrt(2) K: 1.27 at 5.6 rad/s
// with the defaults (K = 5, beta / eps0 = 25). The classic remedy is a
// spacing that grows with the own speed (constant time headway: ell_d + h v,
// G = C / (s^2 + C (1 + h s)), string stable for h large enough), which
// changes the spec at every speed. Here the headway acts on the own speed's
// change only, v − vbar with vbar' = (v − vbar) / Tv (G below). The spec
// holds at any steady speed; a speed change dv stretches the spacing by
// h dv, relaxing over Tv.
//
// In the law both become a time-varying spec (eq 5.31 with s_d(t)):
//   alpha_d(t) = alpha_d − delta(t), so that zeta − thetabar = alpha_d, with
//     s_d'  = −delta'  = −(omega_i − thetabar'),
//     s_d'' = −delta'' = thetabar'' − omega_i',   thetabar'' = k2 delta + k1 delta';
//   ell_d(t) = ell_d + h (v − vbar), s_d' = −h (v − vbar) / Tv: the rate
//     without its own-acceleration part h v' (and s_d'' = 0). With h v' in e',
//     the law's own command would feed back into itself within the period
//     (F_n ≈ −2 K h F_{n−1}: it oscillates for 2 K h > 1). Without it the
//     headway acts as stiffness K^2 h on the own speed, i.e. as damping:
//     G = (K_p + K_d s) / (s^2 + K_p (1 + h s HP) + K_d s (1 − (h / Tv) HP)),
//     HP = Tv s / (1 + Tv s), K_p = K^2 + beta / eps0, K_d = 2 K:
//     peak 1.009 at 0.36 rad/s with h = 0.1 s, Tv = 10 s (1.015 with h = 0.2).
// The leader's heading theta_i and turn rate omega_i come from a high-gain
// observer (eq 5.44, the law's eps) on theta_i = (own heading from odometry)
// + (measured theta_ik), fed only the fresh measurements: the sum holds no
// own turning, so the observer needs no model of it. The HGO's theta_ik' +
// omega_k, the obvious estimate, mixes two measurements of the own turning,
// and where the drive lags its commands (the world's velocity loop) the HGO's
// model theta_ik'' = omega_i' − omega_k' (the commanded omega_k') no longer
// cancels the measured omega_k: the own turning feeds back through e' and the
// loop oscillates (visform-sim --drive-gain shows it). Leaving omega_i out of
// delta' (omegabar in its place) does not do either: e' then holds the
// leader's fast turning and the chain amplifies again. PSFB, which knows
// omega_i, uses it.
// omega_i' stays unknown: zeta − thetabar does not depend on the leader's
// heading, so the −omega_i' of alpha'' (eq 5.15) and that of s_d'' cancel;
// OFB and RSFB leave both out, PSFB keeps both.

#include <optional>

#include <Eigen/Core>

#include "visform/control/law_config.hpp"
#include "visform/estimation/high_gain_observer.hpp"

namespace visform::control {

// The time-varying lf spec of one control period.
struct ShapedSpec {
  Eigen::Vector2d s_d = Eigen::Vector2d::Zero();      // (ell_d(t), alpha_d(t))
  Eigen::Vector2d s_d_dot = Eigen::Vector2d::Zero();  // its rate
  Eigen::Vector2d s_d_ddot = Eigen::Vector2d::Zero();  // alpha row without the leader's omega_i'
  double delta = 0.0;  // theta_i − thetabar [rad]
  bool omega_known = false;  // omega_i was given: s_d'' wants −omega_i' where it is known
};

class StringReference {
 public:
  // The lf spec (ell_d, alpha_d); its lever arm is L = ell_d cos alpha_d.
  // hgo: the law's observer settings (eps, alpha, rate bound).
  StringReference(const StringConfig& cfg, double ell_d, double alpha_d,
                  const estimation::HighGainObserverConfig& hgo);

  // Forget the filter (the next update starts it at the measured heading).
  void reset() { started_ = false; }

  // One control period dt. theta_i: the leader's heading in the follower's
  // odometry frame (own dead-reckoned heading + measured theta_ik) if this
  // period brought a measurement; omega_i: the leader's turn rate if known
  // (PSFB; else the observer's); v: the own speed.
  ShapedSpec update(std::optional<double> theta_i, std::optional<double> omega_i, double v,
                    double dt);
  bool started() const { return started_; }

  double thetaBar() const { return theta_bar_; }
  double omegaBar() const { return omega_bar_; }  // estimate of the leader's turn rate
  // Time constants T and Tw at a speed [s].
  double headingLag(double speed) const;
  double turnLag(double speed) const;

 private:
  StringConfig cfg_;
  double ell_d_, alpha_d_, lever_;
  estimation::HighGainObserver heading_obs_;  // theta_i, omega_i
  bool started_ = false;
  double theta_bar_ = 0.0;
  double omega_bar_ = 0.0;
  double v_bar_ = 0.0;
};

}  // namespace visform::control

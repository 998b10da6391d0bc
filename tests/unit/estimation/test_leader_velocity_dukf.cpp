// §4.4–4.5: the leader–follower dual UKF. Model terms checked against two
// simulated unicycles; the §4.5 experiment (x0, P_x0, w0, P_w0, n̄, R_n of the
// thesis) run open loop, as a full dual filter, and closed loop with a simple
// follower law, printing the MSEs next to the thesis'.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/core/rng.hpp"
#include "visform/estimation/leader_velocity_dukf.hpp"
#include "visform/estimation/rk4.hpp"

namespace visform::estimation {
namespace {

using core::wrapAngle;

// A unicycle (eq 4.52): q = (x, y, θ).
Eigen::Vector3d unicycleStep(const Eigen::Vector3d& q, double v, double w, double dt) {
  const auto qdot = [&](const Eigen::VectorXd& s) -> Eigen::VectorXd {
    return Eigen::Vector3d(v * std::cos(s(2)), v * std::sin(s(2)), w);
  };
  return rk4Step(qdot, q, dt);
}

// (ℓ, α, θ12) of leader q1 seen from follower q2 with camera offset d (eq 4.53–4.55).
Eigen::Vector3d relative(const Eigen::Vector3d& q1, const Eigen::Vector3d& q2, double d) {
  const double xc = q2(0) + d * std::cos(q2(2)), yc = q2(1) + d * std::sin(q2(2));
  const double zeta = std::atan2(q1(1) - yc, q1(0) - xc);
  return {std::hypot(q1(0) - xc, q1(1) - yc), wrapAngle(zeta - q1(2)), wrapAngle(q1(2) - q2(2))};
}

// (ℓ, α, β) with β = α + θ12.
Eigen::Vector3d polarState(const Eigen::Vector3d& q1, const Eigen::Vector3d& q2, double d) {
  const Eigen::Vector3d r = relative(q1, q2, d);
  return {r(0), r(1), wrapAngle(r(1) + r(2))};
}

TEST(LeaderFollowerModel, RatesMatchFiniteDifferencesOfTwoUnicycles) {
  core::Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d q1(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3));
    const Eigen::Vector3d q2(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3));
    const double d = trial % 2 ? 0.0 : rng.uniform(0.05, 0.3);
    const Eigen::Vector2d u1(rng.uniform(-1, 1), rng.uniform(-1, 1)),
        u2(rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Eigen::Vector3d x = polarState(q1, q2, d);
    if (x(0) < 0.3) continue;
    const double h = 1e-6;
    const Eigen::Vector3d xp =
        polarState(unicycleStep(q1, u1(0), u1(1), h), unicycleStep(q2, u2(0), u2(1), h), d);
    const Eigen::Vector3d xm =
        polarState(unicycleStep(q1, u1(0), u1(1), -h), unicycleStep(q2, u2(0), u2(1), -h), d);
    Eigen::Vector3d fd = xp - xm;
    fd(1) = wrapAngle(fd(1));
    fd(2) = wrapAngle(fd(2));
    fd /= 2 * h;
    const Eigen::Vector3d model = leaderFollowerRates(x, u2, u1, d);
    EXPECT_LT((fd - model).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
  }
}

// §4.5 settings.
const Eigen::Vector3d kBias(-0.0702, 0.0248, 0.0236);
const Eigen::Vector3d kRn(0.07, 0.03, 0.03);
const Eigen::Vector3d kInjection(0.0035, 0.015, 0.015);
constexpr double kD = 0.1;  // camera offset (not given in §4.5; TXT-like)
// Thesis MSEs (closed loop, Figs. 4.34–4.37).
constexpr double kThesis[5] = {1.821e-4, 5.730e-5, 6.029e-6, 3.648e-4, 5.272e-7};

enum class Mode { OpenLoop, Dual, ClosedLoop };  // Dual: LeaderVelocityDukf, follower open loop

struct Mse {
  double ell = 0, alpha = 0, theta = 0, v = 0, w = 0;
  double raw_ell = 0, raw_alpha = 0, raw_theta = 0;  // of the (bias-corrected) measurements
  double ss_v = 0, ss_w = 0;                         // velocity MSEs over t ≥ 5 s
};

struct Scenario {
  double dt = 0.03;        // camera period [s]
  double duration = 60.0;  // [s]
  double v_leader = 0.3;   // straight line, ω = 0
  double w_leader = 0.0;
  Eigen::Vector2d Pw0 = Eigen::Vector2d(500.0, 0.01);
  bool inject = false;
  std::uint64_t seed = 1;
  bool rn_is_std = false;  // read R_n's entries as standard deviations
  Eigen::Vector3d qx = Eigen::Vector3d(1e-4, 1e-4, 1e-5);
  Eigen::Vector2d qw = Eigen::Vector2d(1e-3, 1e-5);
  double forgetting = 1.0;
  bool joint = false;
};

// Initial configuration of §4.5: x0 = [1.5, 0.25, 0, 1.047, 0.233, 0.232]:
// leader pose (1.5, 0.25, 0), (ℓ, α, β) = (1.047, 0.233, 0.232).
void initialPoses(Eigen::Vector3d& q1, Eigen::Vector3d& q2) {
  q1 = Eigen::Vector3d(1.5, 0.25, 0.0);
  const double ell = 1.047, alpha = 0.233, beta = 0.232;
  const double theta2 = q1(2) - (beta - alpha);
  const double zeta = alpha + q1(2);
  const double xc = q1(0) - ell * std::cos(zeta), yc = q1(1) - ell * std::sin(zeta);
  q2 = Eigen::Vector3d(xc - kD * std::cos(theta2), yc - kD * std::sin(theta2), theta2);
}

// A simple follower law (not the thesis' §5 laws): feedback linearisation of
// (ℓ, α) for d ≠ 0 with the DUKF's estimates, ℓ̇ = k(ℓd − ℓ), α̇ = k(αd − α).
Eigen::Vector2d followerLaw(const LeaderVelocityEstimate& e, double ell_d, double alpha_d) {
  const double k = 1.0;
  const double a = e.v_leader * std::cos(e.alpha) - k * (ell_d - e.ell);
  const double b =
      -e.v_leader * std::sin(e.alpha) / e.ell - e.w_leader - k * wrapAngle(alpha_d - e.alpha);
  const double v2 = a * std::cos(e.beta) - e.ell * b * std::sin(e.beta);
  const double w2 = (a * std::sin(e.beta) + e.ell * b * std::cos(e.beta)) / kD;
  return {std::clamp(v2, -1.6, 1.6), std::clamp(w2, -3.0, 3.0)};
}

LeaderVelocityDukfConfig thesisConfig(const Scenario& sc) {
  LeaderVelocityDukfConfig cfg;
  cfg.d = kD;
  cfg.x0 = Eigen::Vector3d(1.047, 0.233, 0.232);
  cfg.Px0 = Eigen::Vector3d(10.0, 10.0, 10.0).asDiagonal();
  cfg.w0 = Eigen::Vector2d::Zero();
  cfg.Pw0 = sc.Pw0.asDiagonal();
  cfg.Rn = sc.rn_is_std ? Eigen::Matrix3d(kRn.cwiseProduct(kRn).asDiagonal())
                        : Eigen::Matrix3d(kRn.asDiagonal());
  cfg.Qx = sc.qx.asDiagonal();
  cfg.Qw = sc.qw.asDiagonal();
  cfg.forgetting = sc.forgetting;
  cfg.mode = sc.joint ? LeaderFilterMode::Joint : LeaderFilterMode::Dual;
  cfg.n_bias = kBias;
  if (sc.inject) cfg.injection_cov = Eigen::Matrix3d(kInjection.asDiagonal());
  cfg.injection_seed = sc.seed + 1000;
  return cfg;
}

Mse run(Mode mode, const Scenario& sc, bool verbose = false) {
  core::Rng rng(sc.seed);
  Eigen::Vector3d q1, q2;
  initialPoses(q1, q2);
  const LeaderVelocityDukfConfig cfg = thesisConfig(sc);
  // Open loop / dual: the DualUkf on the same model, with or without the
  // thesis' open-loop overrides. Closed loop: LeaderVelocityDukf + law.
  DualUkfConfig dc;
  dc.Rn = cfg.Rn;
  dc.parameter.forgetting = cfg.forgetting;
  dc.parameter.max_variance = cfg.max_parameter_variance;
  if (cfg.injection_cov) dc.injection_cov = *cfg.injection_cov;
  dc.injection_seed = cfg.injection_seed;
  dc.Rv_x = cfg.Qx * sc.dt;
  dc.parameter.Rv = cfg.Qw * sc.dt;
  DualUkf dual(leaderFollowerDualModel(kD, kBias), *cfg.x0, cfg.Px0, cfg.w0, cfg.Pw0, dc);
  LeaderVelocityDukf lv(cfg);
  Eigen::Vector2d u2(sc.v_leader, 0.0);  // open loop: follower drives like the leader
  Mse m;
  const int steps = static_cast<int>(std::round(sc.duration / sc.dt));
  Eigen::Vector3d x_prev = polarState(q1, q2, kD);
  LeaderVelocityEstimate est;
  int n_ss = 0;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * sc.dt;
    if (k > 0) {
      const int sub = 10;
      for (int i = 0; i < sub; ++i) {
        q1 = unicycleStep(q1, sc.v_leader, sc.w_leader, sc.dt / sub);
        q2 = unicycleStep(q2, u2(0), u2(1), sc.dt / sub);
      }
    }
    const Eigen::Vector3d rel = relative(q1, q2, kD);
    const Eigen::Vector3d x_true = polarState(q1, q2, kD);
    Eigen::Vector3d y;
    for (int i = 0; i < 3; ++i) y(i) = rel(i) + kBias(i) + rng.normal(0.0, std::sqrt(cfg.Rn(i, i)));
    double ell, alpha, theta, v, w;
    if (mode != Mode::OpenLoop) {
      est = lv.update(t, y(0), y(1), y(2), u2(0), u2(1));
      ell = est.ell, alpha = est.alpha, theta = est.theta, v = est.v_leader, w = est.w_leader;
      if (mode == Mode::ClosedLoop) u2 = followerLaw(est, 0.8, 0.0);
    } else {
      Eigen::VectorXd u(3);
      u << u2(0), u2(1), k == 0 ? 0.0 : sc.dt;
      StepOverrides ov;
      ov.w_for_state = Eigen::Vector2d(sc.v_leader, sc.w_leader);
      ov.x_for_parameters = Eigen::VectorXd(x_prev);
      dual.step(u, y, ov);
      const Eigen::VectorXd& xs = dual.state();
      ell = xs(0), alpha = xs(1), theta = wrapAngle(xs(2) - xs(1));
      v = dual.parameters()(0), w = dual.parameters()(1);
    }
    m.ell += std::pow(ell - rel(0), 2);
    m.alpha += std::pow(wrapAngle(alpha - rel(1)), 2);
    m.theta += std::pow(wrapAngle(theta - rel(2)), 2);
    m.v += std::pow(v - sc.v_leader, 2);
    m.w += std::pow(w - sc.w_leader, 2);
    if (t >= 5.0) {
      m.ss_v += std::pow(v - sc.v_leader, 2);
      m.ss_w += std::pow(w - sc.w_leader, 2);
      ++n_ss;
    }
    m.raw_ell += std::pow(y(0) - kBias(0) - rel(0), 2);
    m.raw_alpha += std::pow(y(1) - kBias(1) - rel(1), 2);
    m.raw_theta += std::pow(y(2) - kBias(2) - rel(2), 2);
    if (verbose && k % static_cast<int>(10.0 / sc.dt) == 0)
      std::printf("  t %5.1f  ell %.3f (%.3f)  alpha %.3f (%.3f)  v %.3f  w %.4f\n", t, ell, rel(0),
                  alpha, rel(1), v, w);
    x_prev = x_true;
  }
  const double n = steps + 1;
  m.ell /= n, m.alpha /= n, m.theta /= n, m.v /= n, m.w /= n;
  m.raw_ell /= n, m.raw_alpha /= n, m.raw_theta /= n;
  m.ss_v /= n_ss, m.ss_w /= n_ss;
  return m;
}

void printMse(const std::string& name, const Mse& m) {
  std::printf("%-36s %.3e %.3e %.3e %.3e %.3e | %.2e %.2e | %.2e %.2e %.2e\n", name.c_str(), m.ell,
              m.alpha, m.theta, m.v, m.w, m.ss_v, m.ss_w, m.raw_ell, m.raw_alpha, m.raw_theta);
}

void printHeader() {
  std::printf("%-36s %-9s %-9s %-9s %-9s %-9s | %-8s %-8s | raw measurement MSE\n", "MSE", "e_ell",
              "e_alpha", "e_theta", "e_v", "e_w", "e_v t>5", "e_w t>5");
  std::printf("%-36s %.3e %.3e %.3e %.3e %.3e |\n", "thesis (closed loop, Figs 4.34-4.37)",
              kThesis[0], kThesis[1], kThesis[2], kThesis[3], kThesis[4]);
}

// Within `factor` of the thesis' value, either way.
void expectSameOrder(double got, double thesis, double factor, const char* what) {
  EXPECT_LT(got, thesis * factor) << what;
  EXPECT_GT(got, thesis / factor) << what;
}

void expectSmoothed(const Mse& m, double factor) {
  // The filter beats the raw (bias-corrected) measurements by `factor` in MSE.
  EXPECT_LT(m.ell, factor * m.raw_ell);
  EXPECT_LT(m.alpha, factor * m.raw_alpha);
  EXPECT_LT(m.theta, factor * m.raw_theta);
}

// What the thesis calls "closed loop" (Figs 4.34–4.37) is the dual filter of
// Fig. 4.13 with its two UKFs feeding each other, as opposed to its "open
// loop" (each UKF fed the true values of the other's unknowns); it does not
// mention a follower control law. Row "dual, follower open loop" below is that
// filter; row "closed loop" also closes a simple follower law on the
// estimates. Both land at the same MSEs.
//
// Why e_v and e_ω are further from the thesis than the states (not resolved):
// * e_v over the whole run is dominated by the first second. With
//   P_w0(v) = 10 (σ 3.2 m/s) the first noisy samples (σ_ℓ 7 cm at 33 Hz)
//   throw v̂ to about ±1 m/s (1.29 m/s at t = 0.3 s with seed 1) before it
//   settles within ~2 s. A leader at 0.1 m/s instead of 0.3 gives the same
//   e_v (so it is not the initial error v − w0), and across noise seeds 1–5
//   the whole-run e_v spans 2.2e-3 … 1.4e-2 (6–37× the thesis), while after
//   5 s it is 6–8e-4 for every seed (about 2×). WholeRunVelocityError… below
//   asserts this.
// * e_ω after 5 s is ~1e-5 (20×; ω̂ noise ~3 mrad/s, the thesis' 5.3e-7 is
//   0.7 mrad/s). Switching the ω random walk off (Q_w(ω) = 0) leaves it
//   unchanged; a 10× larger state process noise Q_x halves it but makes e_α
//   and e_θ 2.5× worse. No setting tried reaches the thesis' e_ω.
// * §4.5 does not give the run's duration, the leader's and follower's
//   velocity profiles, d, the camera period, Q_x or the forgetting factor
//   λ_v of §3.4 (R_v = (1/λ_v − 1) R_w); the values below are our choices.
//
// §4.5 reads "measurement noise covariance R_n = diag(0.07, 0.03, 0.03)". As
// variances that is σ_ℓ = 26 cm at ℓ ≈ 1 m, far from the 3 % / 5 % accuracy the
// same section reports for the vision system, and with it no filter reaches the
// thesis' MSEs (table below, "R_n as variances"); read as standard deviations
// (σ_ℓ = 7 cm, σ_α = σ_θ = 1.7°) the results are of the thesis' order. The
// leader drives a straight line at 0.3 m/s (not given in the thesis; ω = 0
// fits P_w0(ω) = 0.01 and the tiny e_ω), camera at 33 Hz, 60 s, d = 0.1 m.
TEST(LeaderVelocityDukf, Section45Experiments) {
  printHeader();
  for (bool as_std : {true, false}) {
    std::printf("-- R_n entries read as %s\n",
                as_std ? "standard deviations" : "variances (literal)");
    Scenario sc;
    sc.rn_is_std = as_std;
    const Mse open = run(Mode::OpenLoop, sc);
    printMse("open loop, Pw0 (500, 0.01)", open);
    sc.inject = true;
    const Mse open_inj = run(Mode::OpenLoop, sc);
    printMse("open loop + noise injection", open_inj);
    sc.inject = false;
    const Mse dual = run(Mode::Dual, sc);
    printMse("dual, follower open loop", dual);
    sc.Pw0 = Eigen::Vector2d(10.0, 0.01);
    const Mse closed = run(Mode::ClosedLoop, sc);
    printMse("closed loop, Pw0 (10, 0.01)", closed);
    sc.inject = true;
    const Mse closed_inj = run(Mode::ClosedLoop, sc);
    printMse("closed loop + noise injection", closed_inj);
    sc.inject = false;
    sc.joint = true;
    const Mse joint = run(Mode::ClosedLoop, sc);
    printMse("closed loop, joint UKF (not thesis)", joint);

    for (const Mse* m : {&open, &dual, &closed, &joint}) expectSmoothed(*m, 0.2);
    // §4.5 reports that injecting noise into the parameter filter's output
    // improves the velocity estimate; here it does not (seen: e_v and e_ω
    // worse in both runs) — it only adds noise to ŵ. It still filters.
    expectSmoothed(closed_inj, 0.5);
    EXPECT_GT(open_inj.ss_v, open.ss_v);
    if (as_std) {
      // Closed-loop dual UKF against the thesis' closed-loop MSEs.
      expectSameOrder(closed.ell, kThesis[0], 10.0, "e_ell");
      expectSameOrder(closed.alpha, kThesis[1], 10.0, "e_alpha");
      expectSameOrder(closed.theta, kThesis[2], 10.0, "e_theta");
      // Leader velocities: the whole-run MSE is dominated by the first
      // seconds (v starts at 0); after them the estimate is of the thesis' order.
      expectSameOrder(closed.ss_v, kThesis[3], 10.0, "e_v (t >= 5 s)");
      EXPECT_LT(closed.v, 100.0 * kThesis[3]);
      EXPECT_LT(closed.ss_w, 100.0 * kThesis[4]);
      // The joint UKF is at least as good on every state and on v.
      EXPECT_LT(joint.ell, closed.ell);
      EXPECT_LT(joint.ss_v, closed.ss_v);
    }
  }
}

// The thesis' closed loop (coupled dual UKF, P_w0 = diag(10, 0.01), R_n as
// standard deviations) over five noise seeds: after the first seconds e_v is
// within 10× of the thesis for every seed, and the whole-run e_v is mostly
// that first transient.
TEST(LeaderVelocityDukf, WholeRunVelocityErrorIsTheFirstSecondsTransient) {
  printHeader();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Scenario sc;
    sc.rn_is_std = true;
    sc.Pw0 = Eigen::Vector2d(10.0, 0.01);
    sc.seed = seed;
    const Mse m = run(Mode::Dual, sc);
    printMse("dual (thesis closed loop), seed " + std::to_string(seed), m);
    expectSameOrder(m.ss_v, kThesis[3], 10.0, "e_v (t >= 5 s)");
    EXPECT_GT(m.v, 2.0 * m.ss_v) << "seed " << seed;
    EXPECT_LT(m.ss_w, 100.0 * kThesis[4]) << "seed " << seed;
  }
}

TEST(LeaderVelocityDukf, InitialisesFromFirstMeasurementAndPredictsWhenBlind) {
  LeaderVelocityDukfConfig cfg;
  cfg.d = kD;
  cfg.n_bias = Eigen::Vector3d(0.01, 0.0, 0.0);
  // Small noise so that the UKF mean equals the propagated point (with the
  // default R_n the spread in β lowers E[cos β] and ℓ shrinks ~5 mm less).
  cfg.Rn = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
  LeaderVelocityDukf f(cfg);
  EXPECT_FALSE(f.estimate().valid);
  EXPECT_FALSE(f.predict(0.0, 0.0, 0.0).valid);  // nothing to predict from yet
  const LeaderVelocityEstimate e0 = f.update(1.0, 1.21, 0.2, 0.1, 0.0, 0.0);
  ASSERT_TRUE(e0.valid);
  EXPECT_NEAR(e0.ell, 1.2, 1e-12);  // bias removed
  EXPECT_NEAR(e0.alpha, 0.2, 1e-12);
  EXPECT_NEAR(e0.beta, 0.3, 1e-12);
  EXPECT_NEAR(e0.theta, 0.1, 1e-12);
  // Leader unseen for 0.3 s while the follower drives at it at 0.5 m/s with
  // the leader's velocity estimate still 0: the model is integrated forward.
  const LeaderVelocityEstimate e1 = f.predict(1.3, 0.5, 0.0);
  Eigen::VectorXd x(3);
  x << 1.2, 0.2, 0.3;
  for (int i = 0; i < 300; ++i)
    x = rk4Step(
        [&](const Eigen::VectorXd& s) -> Eigen::VectorXd {
          return leaderFollowerRates(s, Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d::Zero(), kD);
        },
        x, 1e-3);
  EXPECT_LT(x(0), 1.2 - 0.1);
  EXPECT_NEAR(e1.ell, x(0), 2e-3);
  EXPECT_NEAR(e1.beta, x(2), 2e-3);
  EXPECT_GT(e1.P_state(0, 0), e0.P_state(0, 0));  // uncertainty grows
  // A gap longer than max_gap restarts from the next measurement.
  const LeaderVelocityEstimate e2 = f.update(3.0, 0.91, 0.1, 0.0, 0.0, 0.0);
  EXPECT_NEAR(e2.ell, 0.9, 1e-12);
  EXPECT_THROW(f.update(3.1, std::nan(""), 0.0, 0.0, 0.0, 0.0), core::InputError);
}

TEST(LeaderVelocityDukf, FollowsAChangeOfLeaderSpeed) {
  // Leader 0.3 m/s, then 0.6 m/s from t = 30 s; the follower keeps its
  // distance with the law above. The random walk on v (Q_w) lets the
  // estimate follow within a few seconds.
  for (LeaderFilterMode mode : {LeaderFilterMode::Dual, LeaderFilterMode::Joint}) {
    LeaderVelocityDukfConfig cfg;
    cfg.d = kD;
    cfg.mode = mode;
    cfg.Rn = Eigen::Vector3d(0.01 * 0.01, 0.01 * 0.01, 0.01 * 0.01).asDiagonal();
    cfg.Pw0 = Eigen::Vector2d(10.0, 0.01).asDiagonal();
    LeaderVelocityDukf f(cfg);
    core::Rng rng(9);
    Eigen::Vector3d q1, q2;
    initialPoses(q1, q2);
    Eigen::Vector2d u2(0.3, 0.0);
    const double dt = 0.03;
    double v1 = 0.3, max_late_err = 0.0;
    for (int k = 0; k <= 2000; ++k) {
      const double t = k * dt;
      v1 = t < 30.0 ? 0.3 : 0.6;
      if (k > 0)
        for (int i = 0; i < 10; ++i) {
          q1 = unicycleStep(q1, v1, 0.0, dt / 10);
          q2 = unicycleStep(q2, u2(0), u2(1), dt / 10);
        }
      const Eigen::Vector3d rel = relative(q1, q2, kD);
      const LeaderVelocityEstimate e =
          f.update(t, rel(0) + rng.normal(0.0, 0.01), rel(1) + rng.normal(0.0, 0.01),
                   rel(2) + rng.normal(0.0, 0.01), u2(0), u2(1));
      u2 = followerLaw(e, 1.0, 0.2);
      if ((t > 20.0 && t < 30.0) || t > 40.0)
        max_late_err = std::max(max_late_err, std::abs(e.v_leader - v1));
    }
    std::printf("%s: max |v̂ − v| away from the change: %.3f m/s\n",
                mode == LeaderFilterMode::Dual ? "dual" : "joint", max_late_err);
    EXPECT_LT(max_late_err, 0.1);
  }
}

}  // namespace
}  // namespace visform::estimation

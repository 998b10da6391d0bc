#pragma once
// Per-leader estimate of the measured polar state x_{*,1} = (ell, alpha, theta)
// and its rates x_{*,2}, from a sampled-data high-gain observer (eq 5.44).
// Samples may be fresh or held; a lost leader is predicted through, and the
// observer is re-initialised when the leader is seen again.

#include <vector>

#include <Eigen/Core>

#include "visform/control/follower.hpp"
#include "visform/estimation/high_gain_observer.hpp"
#include "visform/model/first_order.hpp"
#include "visform/model/polar_state.hpp"

namespace visform::control {

struct RelativeEstimate {
  model::LeaderFollowerState x;  // the measurement when fresh, else the observer's prediction
  model::PolarRates rates;       // observer rates, saturated against peaking
};

class RelativeEstimator {
 public:
  RelativeEstimator(const std::vector<double>& alpha, double eps, double rate_bound);

  // One control period of length dt. `accel` is the known part of
  // (ell'', alpha'', theta'') over the period (phi_0 of eq 5.44; zero = none),
  // used when the observer has relative degree 2 (alpha of size 2).
  void update(const LeaderView& view, bool fresh, double dt, const Eigen::Vector3d& accel);

  bool initialized() const { return hgo_.initialized(); }
  bool tracking() const { return tracking_; }  // the last update had a valid view
  RelativeEstimate estimate() const;

 private:
  estimation::HighGainObserver hgo_;  // channels (ell, alpha, theta), relative degree 2
  bool tracking_ = false;
  bool measured_now_ = false;
  Eigen::Vector3d last_y_ = Eigen::Vector3d::Zero();
};

}  // namespace visform::control

#include "visform/control/relative_estimator.hpp"

#include "visform/core/angles.hpp"

namespace visform::control {

RelativeEstimator::RelativeEstimator(const std::vector<double>& alpha, double eps,
                                     double rate_bound)
    : hgo_(alpha, eps, 3, rate_bound) {}

void RelativeEstimator::update(const LeaderView& view, bool fresh, double dt,
                               const Eigen::Vector3d& accel) {
  measured_now_ = false;
  if (!view.valid) {  // keep predicting through the gap
    if (hgo_.initialized()) {
      if (hgo_.order() == 2) {
        hgo_.predict(dt, accel);
      } else {
        hgo_.predict(dt);
      }
    }
    tracking_ = false;
    return;
  }
  const Eigen::Vector3d y(view.ell, view.alpha, view.theta);
  if (!hgo_.initialized() || !tracking_) {  // first sight or reacquired: re-initialise
    hgo_.reset(y);
    tracking_ = true;
    measured_now_ = true;
    last_y_ = y;
    return;
  }
  // The known input drives the highest derivative: s'' only for relative degree 2.
  if (hgo_.order() == 2) {
    hgo_.predict(dt, accel);
  } else {
    hgo_.predict(dt);
  }
  if (!fresh) return;
  // Angles enter the observer unwrapped next to its own estimate.
  const Eigen::VectorXd xhat = hgo_.rawEstimate().col(0);
  const Eigen::Vector3d yu(y(0), xhat(1) + core::angleDiff(y(1), xhat(1)),
                           xhat(2) + core::angleDiff(y(2), xhat(2)));
  hgo_.correct(yu);
  measured_now_ = true;
  last_y_ = y;
}

RelativeEstimate RelativeEstimator::estimate() const {
  RelativeEstimate out;
  if (!hgo_.initialized()) return out;
  const Eigen::MatrixXd e = hgo_.estimate();
  const Eigen::Vector3d x1 = measured_now_ ? last_y_ : Eigen::Vector3d(e.col(0));
  out.x = model::fromMeasurement(x1(0), x1(1), x1(2));
  out.rates = {e(0, 1), e(1, 1), e(2, 1)};
  return out;
}

}  // namespace visform::control

#include "visform/estimation/model_functions.hpp"

#include <algorithm>
#include <cmath>

namespace visform::estimation {

Eigen::MatrixXd numericJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& g,
                                const Eigen::VectorXd& x, double rel_step) {
  const Eigen::VectorXd g0 = g(x);
  Eigen::MatrixXd j(g0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double step = rel_step * std::max(1.0, std::abs(x(i)));
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += step;
    xm(i) -= step;
    j.col(i) = (g(xp) - g(xm)) / (2.0 * step);
  }
  return j;
}

}  // namespace visform::estimation

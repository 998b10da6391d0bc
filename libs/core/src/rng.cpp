#include "visform/core/rng.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace visform::core {

std::uint64_t Rng::mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The distributions below are written out rather than taken from <random>:
// std::normal_distribution's output is implementation-defined, and runs must
// reproduce bit for bit across machines (lockstep determinism).
double Rng::uniform(double lo, double hi) {
  const double u = static_cast<double>(engine_() >> 11) * 0x1.0p-53;  // [0, 1)
  return lo + (hi - lo) * u;
}

double Rng::normal(double mean, double stddev) {
  // Box–Muller; u1 in (0, 1] so the log is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return mean + stddev * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

int Rng::uniformInt(int lo, int hi) {
  const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1);
  return lo + static_cast<int>(engine_() % span);
}

Eigen::VectorXd Rng::gaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov) {
  Eigen::VectorXd z(mean.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = normal();
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success) {
    // Semi-definite covariance (e.g. a zero entry): fall back to the diagonal.
    return mean + (cov.diagonal().cwiseMax(0.0).cwiseSqrt().array() * z.array()).matrix();
  }
  return mean + llt.matrixL() * z;
}

}  // namespace visform::core

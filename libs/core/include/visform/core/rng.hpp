#pragma once
// Deterministic, seeded random numbers. There is no global generator in
// visform: every component that needs randomness takes an Rng (or a seed).

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace visform::core {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : seed_(seed), engine_(mix(seed)) {}

  // An independent stream derived from this generator's seed and `stream`;
  // the same (seed, stream) always gives the same sequence.
  Rng fork(std::uint64_t stream) const { return Rng(mix(seed_ ^ mix(stream + 0x9E3779B97F4A7C15ULL))); }

  double uniform(double lo = 0.0, double hi = 1.0);
  double normal(double mean = 0.0, double stddev = 1.0);
  int uniformInt(int lo, int hi);  // inclusive
  // x ~ N(mean, cov) through the Cholesky factor of cov.
  Eigen::VectorXd gaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov);

  std::mt19937_64& engine() { return engine_; }
  std::uint64_t seed() const { return seed_; }

 private:
  static std::uint64_t mix(std::uint64_t z);  // splitmix64 finaliser
  std::uint64_t seed_;
  std::mt19937_64 engine_;
};

}  // namespace visform::core

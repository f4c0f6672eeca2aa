// Seeded random numbers. Library code never uses std::random_device or a global engine (DESIGN.md 1.4);
// one Rng is passed in. The distributions are implemented here (not std::normal_distribution, whose
// algorithm differs between standard libraries) so a seed gives the same numbers everywhere.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace pgff {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  /// Raw 64 random bits (xoshiro256**).
  std::uint64_t NextU64();
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [0, n), n > 0, without modulo bias.
  std::uint64_t UniformIndex(std::uint64_t n);
  /// Standard normal (Marsaglia polar method).
  double Gaussian();
  double Gaussian(double mean, double stddev) { return mean + stddev * Gaussian(); }
  /// Vector of independent standard normals.
  Eigen::VectorXd GaussianVector(int n);
  /// Sample of N(0, covariance) through a Cholesky (LDLT) factor; covariance must be PSD.
  Eigen::VectorXd MultivariateGaussian(const Eigen::MatrixXd& covariance);

  /// An independent stream derived from this generator's seed and a stream id, for per-module or per-thread
  /// use that stays deterministic whatever the scheduling.
  Rng Split(std::uint64_t stream_id) const;

 private:
  std::uint64_t seed_;
  std::uint64_t state_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace pgff

#include "pgff/common/rng.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "pgff/common/error.h"

namespace pgff {

namespace {

std::uint64_t SplitMix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

Rng::Rng(std::uint64_t seed) : seed_(seed) {
  std::uint64_t x = seed;
  for (auto& s : state_) s = SplitMix64(x);
}

std::uint64_t Rng::NextU64() {
  const std::uint64_t result = Rotl(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = Rotl(state_[3], 45);
  return result;
}

double Rng::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

std::uint64_t Rng::UniformIndex(std::uint64_t n) {
  PGFF_CHECK(n > 0, "UniformIndex needs n > 0");
  const std::uint64_t limit = (~std::uint64_t{0} / n) * n;  // reject the biased tail
  std::uint64_t r;
  do {
    r = NextU64();
  } while (r >= limit);
  return r % n;
}

double Rng::Gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

Eigen::VectorXd Rng::GaussianVector(int n) {
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) out[i] = Gaussian();
  return out;
}

Eigen::VectorXd Rng::MultivariateGaussian(const Eigen::MatrixXd& covariance) {
  PGFF_CHECK(covariance.rows() == covariance.cols(), "covariance must be square");
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(covariance);
  const Eigen::VectorXd d = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
  const Eigen::VectorXd z = GaussianVector(static_cast<int>(covariance.rows()));
  // covariance = P^T L D L^T P  =>  x = P^T L sqrt(D) z.
  Eigen::VectorXd x = ldlt.matrixL() * (d.asDiagonal() * z);
  return ldlt.transpositionsP().transpose() * x;
}

Rng Rng::Split(std::uint64_t stream_id) const {
  std::uint64_t x = seed_ ^ (0xD1B54A32D192ED03ULL * (stream_id + 1));
  return Rng(SplitMix64(x));
}

}  // namespace pgff

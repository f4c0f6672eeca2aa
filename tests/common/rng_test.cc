#include "pgff/common/rng.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

namespace pgff {
namespace {

TEST(RngTest, SameSeedGivesSameSequence) {
  Rng a(42), b(42), c(43);
  bool any_differs = false;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    any_differs |= x != c.NextU64();
  }
  EXPECT_TRUE(any_differs);
}

TEST(RngTest, UniformAndGaussianMoments) {
  Rng rng(7);
  const int n = 200000;
  double sum_u = 0, sum_g = 0, sum_g2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum_u += u;
    const double g = rng.Gaussian();
    sum_g += g;
    sum_g2 += g * g;
  }
  // Standard errors: uniform mean 0.29/sqrt(n) ~ 6.5e-4, gaussian mean 2.2e-3, variance ~3.2e-3.
  EXPECT_NEAR(sum_u / n, 0.5, 4e-3);
  EXPECT_NEAR(sum_g / n, 0.0, 1e-2);
  EXPECT_NEAR(sum_g2 / n, 1.0, 1.5e-2);
}

TEST(RngTest, UniformIndexCoversRangeWithoutBias) {
  Rng rng(3);
  int counts[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 50000; ++i) counts[rng.UniformIndex(5)]++;
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(RngTest, MultivariateGaussianMatchesCovariance) {
  Eigen::Matrix3d cov;
  cov << 4.0, 1.0, 0.0, 1.0, 2.0, 0.5, 0.0, 0.5, 1.0;
  Rng rng(11);
  const int n = 100000;
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = rng.MultivariateGaussian(cov);
    sample += x * x.transpose();
  }
  sample /= n;
  EXPECT_LT((sample - cov).cwiseAbs().maxCoeff(), 0.06) << sample;
}

TEST(RngTest, MultivariateGaussianHandlesSingularCovariance) {
  Eigen::Matrix2d cov;
  cov << 1.0, 1.0, 1.0, 1.0;  // all mass on x = y
  Rng rng(5);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d x = rng.MultivariateGaussian(cov);
    EXPECT_NEAR(x[0], x[1], 1e-9);
  }
}

TEST(RngTest, SplitStreamsAreDeterministicAndDistinct) {
  const Rng base(99);
  Rng s1 = base.Split(1), s1_again = base.Split(1), s2 = base.Split(2);
  const std::uint64_t a = s1.NextU64();
  EXPECT_EQ(a, s1_again.NextU64());
  EXPECT_NE(a, s2.NextU64());
}

}  // namespace
}  // namespace pgff

#include "pgff/experiments/wilcoxon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace pgff::experiments {
namespace {

constexpr double kExact = 1e-12;

// Oracle: enumerate all 2^n sign patterns of the ranks 1..n (no ties).
double BruteForceTwoSidedP(std::size_t n, double t_plus) {
  std::uint64_t at_most = 0, at_least = 0;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
    double t = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (mask & (std::uint64_t{1} << i)) t += static_cast<double>(i + 1);
    }
    at_most += t <= t_plus ? 1 : 0;
    at_least += t >= t_plus ? 1 : 0;
  }
  return std::min(
      1.0, 2.0 * static_cast<double>(std::min(at_most, at_least)) / std::ldexp(1.0, static_cast<int>(n)));
}

TEST(Wilcoxon, FiveAllPositiveDifferencesGiveExactTwoOver32) {
  const WilcoxonResult r = WilcoxonSignedRank({1.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_EQ(r.method, "exact");
  EXPECT_EQ(r.n, 5u);
  EXPECT_DOUBLE_EQ(r.t_plus, 15.0);
  EXPECT_DOUBLE_EQ(r.t_minus, 0.0);
  EXPECT_NEAR(r.p_value, 2.0 / 32.0, kExact);  // only the all-plus pattern is as extreme, both tails
}

// Darwin's Zea mays data (Fisher 1935), the example of scipy.stats.wilcoxon's documentation: statistic
// min(T+, T-) = 24, exact two-sided p = 0.041259765625 (= 1352 / 32768).
TEST(Wilcoxon, DarwinZeaMaysMatchesThePublishedExactValue) {
  const WilcoxonResult r = WilcoxonSignedRank({6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75});
  EXPECT_EQ(r.method, "exact");
  EXPECT_DOUBLE_EQ(r.t_minus, 24.0);
  EXPECT_DOUBLE_EQ(r.t_plus, 120.0 - 24.0);
  EXPECT_NEAR(r.p_value, 0.041259765625, kExact);
}

// Hollander & Wolfe (1999), example 3.1 (Hamilton depression scale before/after, n = 9): T+ = 40,
// one-sided P(T+ >= 40) = 10/512 = 0.01953125, so the two-sided p is 0.0390625.
TEST(Wilcoxon, HollanderWolfeDepressionExample) {
  const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  const WilcoxonResult r = WilcoxonSignedRank(x, y);
  EXPECT_EQ(r.method, "exact");
  EXPECT_DOUBLE_EQ(r.t_plus, 40.0);
  EXPECT_NEAR(r.p_value, 0.0390625, kExact);
  const WilcoxonResult swapped = WilcoxonSignedRank(y, x);  // two-sided: symmetric
  EXPECT_DOUBLE_EQ(swapped.t_minus, 40.0);
  EXPECT_NEAR(swapped.p_value, r.p_value, kExact);
}

TEST(Wilcoxon, ExactDistributionMatchesBruteForceEnumeration) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.3, 1.0);
  for (std::size_t n = 1; n <= 14; ++n) {
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<double> d(n);
      for (double& v : d) v = noise(rng);
      const WilcoxonResult r = WilcoxonSignedRank(d);
      ASSERT_EQ(r.method, "exact");
      EXPECT_NEAR(r.p_value, BruteForceTwoSidedP(n, r.t_plus), kExact) << "n " << n << " trial " << trial;
    }
  }
}

// Wilcoxon's zero method: zero differences are dropped before ranking.
TEST(Wilcoxon, ZeroDifferencesAreDiscarded) {
  const WilcoxonResult r = WilcoxonSignedRank({0.0, 1.0, 0.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_EQ(r.n, 5u);
  EXPECT_EQ(r.n_zero, 2u);
  EXPECT_NEAR(r.p_value, 0.0625, kExact);
  const WilcoxonResult none = WilcoxonSignedRank({2.0, 2.0}, {2.0, 2.0});
  EXPECT_EQ(none.method, "none");
  EXPECT_EQ(none.p_value, 1.0);
}

// Ties: midranks and the normal approximation with the textbook tie-corrected variance, by hand:
// d = 1, 1, 2, 3, -4, 5..9: ranks 1.5, 1.5, 3, 4, (5), 6..10, T+ = 50, E = 27.5,
// Var = 10*11*21/24 - (2^3 - 2)/48 = 96.125.
TEST(Wilcoxon, TiesUseMidranksAndTheTieCorrectedNormalApproximation) {
  const WilcoxonResult r = WilcoxonSignedRank({1, 1, 2, 3, -4, 5, 6, 7, 8, 9});
  EXPECT_EQ(r.method, "normal");
  EXPECT_TRUE(r.ties);
  EXPECT_DOUBLE_EQ(r.t_plus, 50.0);
  EXPECT_DOUBLE_EQ(r.t_minus, 5.0);
  const double z = (50.0 - 27.5) / std::sqrt(10.0 * 11.0 * 21.0 / 24.0 - 6.0 / 48.0);
  EXPECT_NEAR(r.z, z, 1e-12);
  EXPECT_NEAR(r.p_value, std::erfc(z / std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(r.p_value, 0.02174, 5e-5);  // 2 (1 - Phi(2.2949))
}

// Values equal up to floating-point noise (0.3 - 0.2 vs 0.1) are ties.
TEST(Wilcoxon, NearlyEqualMagnitudesAreTies) {
  const WilcoxonResult r = WilcoxonSignedRank({0.3 - 0.2, 0.1, 0.5});
  EXPECT_TRUE(r.ties);
  EXPECT_DOUBLE_EQ(r.t_plus, 6.0);
}

// Above kExactMaxN the normal approximation without ties: Var = n(n+1)(2n+1)/24.
TEST(Wilcoxon, LargeSamplesUseTheNormalApproximation) {
  std::vector<double> d;
  for (int i = 1; i <= 60; ++i) d.push_back(i % 4 == 0 ? -i : i);  // ranks = |d|
  const WilcoxonResult r = WilcoxonSignedRank(d);
  EXPECT_EQ(r.method, "normal");
  double t_minus = 0;
  for (int i = 4; i <= 60; i += 4) t_minus += i;
  EXPECT_DOUBLE_EQ(r.t_minus, t_minus);
  const double n = 60, mean = n * (n + 1) / 4, sd = std::sqrt(n * (n + 1) * (2 * n + 1) / 24);
  EXPECT_NEAR(r.p_value, std::erfc(std::abs(r.t_plus - mean) / sd / std::sqrt(2.0)), 1e-12);
}

TEST(Wilcoxon, MidRanksShareTheMeanRank) {
  const std::vector<double> ranks = MidRanks({3.0, 1.0, 3.0, 2.0, 3.0});
  EXPECT_EQ(ranks, (std::vector<double>{4.0, 1.0, 4.0, 2.0, 4.0}));
}

}  // namespace
}  // namespace pgff::experiments

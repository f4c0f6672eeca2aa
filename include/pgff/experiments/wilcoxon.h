// Two-sided Wilcoxon signed-rank test of paired samples (the paper's significance test, section 4.1.4:
// each method's ATE against PGFF's, paired by sequence and run).
//
// Conventions (scipy.stats.wilcoxon's defaults, so that values can be cross-checked there):
//  - Zero differences: Wilcoxon's method. Pairs with x == y are discarded before ranking and n shrinks
//    (Pratt's method would rank them and then drop their ranks; it is not used).
//  - Ties: |d| values within a relative 1e-9 of each other share their mean rank.
//  - Exact null distribution (all 2^n sign patterns equally likely, counted by dynamic programming over
//    the rank sums) when n <= kExactMaxN and there are no ties; otherwise the normal approximation with
//    the conditional mean and variance given the ranks, E[T+] = sum(r) / 2, Var[T+] = sum(r^2) / 4, which
//    is the textbook tie correction n(n+1)(2n+1)/24 - sum(t^3 - t)/48. No continuity correction.
//  - p = 2 min(P(T+ <= t), P(T+ >= t)), at most 1.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace pgff::experiments {

/// Largest number of non-zero differences for which the exact null distribution is used.
inline constexpr std::size_t kExactMaxN = 50;

struct WilcoxonResult {
  std::size_t n = 0;       ///< non-zero differences used
  std::size_t n_zero = 0;  ///< pairs discarded as zero differences
  bool ties = false;       ///< some |d| share a rank
  double t_plus = 0.0;     ///< rank sum of the positive differences (x > y)
  double t_minus = 0.0;    ///< rank sum of the negative differences
  double z = 0.0;          ///< normal approximation only: (T+ - E[T+]) / sd
  double p_value = 1.0;    ///< two-sided; 1 when n == 0
  std::string method;      ///< "exact", "normal" or "none" (n == 0)
};

/// Differences d_i = x_i - y_i of paired samples. Aborts (PGFF_CHECK) if the sizes differ.
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y);

/// The test on the differences directly.
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences);

/// Midranks (1-based) of values, ties (relative 1e-9) sharing their mean rank.
std::vector<double> MidRanks(const std::vector<double>& values);

}  // namespace pgff::experiments

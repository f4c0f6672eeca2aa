#include "pgff/experiments/wilcoxon.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "pgff/common/error.h"

namespace pgff::experiments {

namespace {

bool SameMagnitude(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

// Number of subsets of {1..n} with each rank sum s (the exact null distribution of T+ times 2^n).
std::vector<std::uint64_t> SubsetSumCounts(std::size_t n) {
  const std::size_t max_sum = n * (n + 1) / 2;
  std::vector<std::uint64_t> counts(max_sum + 1, 0);
  counts[0] = 1;
  for (std::size_t rank = 1; rank <= n; ++rank) {
    for (std::size_t s = max_sum; s >= rank; --s) counts[s] += counts[s - rank];
  }
  return counts;
}

double ExactTwoSidedP(std::size_t n, double t_plus) {
  const std::vector<std::uint64_t> counts = SubsetSumCounts(n);
  const auto t = static_cast<std::size_t>(std::llround(t_plus));
  std::uint64_t at_most = 0, at_least = 0;
  for (std::size_t s = 0; s < counts.size(); ++s) {
    if (s <= t) at_most += counts[s];
    if (s >= t) at_least += counts[s];
  }
  const double total = std::ldexp(1.0, static_cast<int>(n));
  return std::min(1.0, 2.0 * static_cast<double>(std::min(at_most, at_least)) / total);
}

}  // namespace

std::vector<double> MidRanks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin + 1;
    while (end < order.size() && SameMagnitude(values[order[end]], values[order[begin]])) ++end;
    const double mean_rank = 0.5 * static_cast<double>(begin + 1 + end);  // ranks begin+1 .. end
    for (std::size_t k = begin; k < end; ++k) ranks[order[k]] = mean_rank;
    begin = end;
  }
  return ranks;
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences) {
  WilcoxonResult r;
  std::vector<double> magnitudes, signs;
  for (double d : differences) {
    if (d == 0.0) {
      ++r.n_zero;  // Wilcoxon's zero method: discarded before ranking
      continue;
    }
    magnitudes.push_back(std::abs(d));
    signs.push_back(d > 0.0 ? 1.0 : -1.0);
  }
  r.n = magnitudes.size();
  if (r.n == 0) {
    r.method = "none";
    return r;
  }
  const std::vector<double> ranks = MidRanks(magnitudes);
  double sum_r = 0.0, sum_r2 = 0.0;
  for (std::size_t i = 0; i < r.n; ++i) {
    (signs[i] > 0.0 ? r.t_plus : r.t_minus) += ranks[i];
    sum_r += ranks[i];
    sum_r2 += ranks[i] * ranks[i];
  }
  std::vector<double> sorted = magnitudes;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 1; i < sorted.size(); ++i) r.ties = r.ties || SameMagnitude(sorted[i], sorted[i - 1]);
  if (r.n <= kExactMaxN && !r.ties) {
    r.method = "exact";
    r.p_value = ExactTwoSidedP(r.n, r.t_plus);
    return r;
  }
  r.method = "normal";
  const double mean = sum_r / 2.0, sd = std::sqrt(sum_r2 / 4.0);
  r.z = sd > 0.0 ? (r.t_plus - mean) / sd : 0.0;
  r.p_value = std::min(1.0, std::erfc(std::abs(r.z) / std::sqrt(2.0)));
  return r;
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y) {
  PGFF_CHECK(x.size() == y.size(), "paired samples of sizes {} and {}", x.size(), y.size());
  std::vector<double> d(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) d[i] = x[i] - y[i];
  return WilcoxonSignedRank(d);
}

}  // namespace pgff::experiments

// Pose pair selection for the RPE (evo's filters.filter_pairs_by_index / filter_pairs_by_path).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pgff/eval/metrics.h"

namespace pgff::eval {

namespace {

std::vector<IndexPair> PairsByFrames(std::size_t size, std::size_t delta, bool all_pairs) {
  std::vector<IndexPair> pairs;
  if (all_pairs) {
    for (std::size_t i = 0; i + delta < size; ++i) pairs.emplace_back(i, i + delta);
  } else {
    for (std::size_t i = 0; i + delta < size; i += delta) pairs.emplace_back(i, i + delta);
  }
  return pairs;
}

std::vector<IndexPair> ConsecutivePairsByPath(const Trajectory& trajectory, double delta_m) {
  std::vector<std::size_t> ids;
  double path_m = 0.0;
  for (std::size_t k = 1; k < trajectory.Size(); ++k) {
    path_m += (trajectory.Position(k) - trajectory.Position(k - 1)).norm();
    if (path_m >= delta_m) {
      ids.push_back(k);
      path_m = 0.0;
    }
  }
  std::vector<IndexPair> pairs;
  for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  return pairs;
}

std::vector<IndexPair> AllPairsByPath(const Trajectory& trajectory, double delta_m, double tolerance_m) {
  std::vector<double> accumulated_m(trajectory.Size(), 0.0);
  for (std::size_t k = 1; k < trajectory.Size(); ++k) {
    accumulated_m[k] = accumulated_m[k - 1] + (trajectory.Position(k) - trajectory.Position(k - 1)).norm();
  }
  std::vector<IndexPair> pairs;
  for (std::size_t i = 0; i + 1 < trajectory.Size(); ++i) {
    // accumulated_m is non-decreasing: the j nearest to the wanted length is at the binary search bound
    // or just before it (the earlier one wins a tie, like numpy's argmin).
    const double wanted_m = accumulated_m[i] + delta_m;
    const auto first = accumulated_m.begin() + static_cast<std::ptrdiff_t>(i + 1);
    auto best = std::lower_bound(first, accumulated_m.end(), wanted_m);
    if (best == accumulated_m.end() ||
        (best != first && std::abs(*(best - 1) - wanted_m) <= std::abs(*best - wanted_m))) {
      --best;
    }
    // The earliest j with the same accumulated length (standing still) is the argmin.
    best = std::lower_bound(first, best + 1, *best);
    if (std::abs((*best - accumulated_m[i]) - delta_m) > tolerance_m) continue;
    pairs.emplace_back(i, static_cast<std::size_t>(best - accumulated_m.begin()));
  }
  return pairs;
}

}  // namespace

std::string RpeOptions::Validate() const {
  if (delta_unit == DeltaUnit::kFrames && (!(delta >= 1.0) || delta != std::floor(delta) || delta > 1e12)) {
    return fmt::format("a delta in frames must be an integer >= 1, found {}", delta);
  }
  if (delta_unit == DeltaUnit::kMeters && (!(delta > 0.0) || !std::isfinite(delta))) {
    return fmt::format("a delta in metres must be a finite number > 0, found {}", delta);
  }
  if (!(all_pairs_relative_tolerance >= 0.0) || !std::isfinite(all_pairs_relative_tolerance)) {
    return fmt::format("all_pairs_relative_tolerance must be >= 0, found {}", all_pairs_relative_tolerance);
  }
  return {};
}

std::vector<IndexPair> SelectPairs(const Trajectory& trajectory, const RpeOptions& options) {
  if (options.delta_unit == DeltaUnit::kFrames) {
    return PairsByFrames(trajectory.Size(), static_cast<std::size_t>(options.delta), options.all_pairs);
  }
  if (options.all_pairs) {
    return AllPairsByPath(trajectory, options.delta, options.delta * options.all_pairs_relative_tolerance);
  }
  return ConsecutivePairsByPath(trajectory, options.delta);
}

}  // namespace pgff::eval

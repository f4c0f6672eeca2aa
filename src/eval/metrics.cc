#include "pgff/eval/metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "pgff/common/error.h"

namespace pgff::eval {

Statistics ComputeStatistics(std::vector<double> errors) {
  Statistics stats;
  stats.n = errors.size();
  if (errors.empty()) return stats;
  const double n = static_cast<double>(errors.size());
  double sum = 0.0;
  double sum_squares = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_squares += e * e;
  }
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sum_squares / n);
  double sum_deviation_squares = 0.0;  // two passes: no cancellation in E[x^2] - E[x]^2
  for (const double e : errors) sum_deviation_squares += (e - stats.mean) * (e - stats.mean);
  stats.std = std::sqrt(sum_deviation_squares / n);
  const auto [min, max] = std::minmax_element(errors.begin(), errors.end());
  stats.min = *min;
  stats.max = *max;
  const std::size_t half = errors.size() / 2;
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(half), errors.end());
  stats.median = errors[half];
  if (errors.size() % 2 == 0) {
    const double lower =
        *std::max_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(half));
    stats.median = 0.5 * (lower + stats.median);
  }
  return stats;
}

double RotationAngleRad(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d axis_sin(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double cos_angle = 0.5 * (R.trace() - 1.0);
  return std::atan2(0.5 * axis_sin.norm(), cos_angle);
}

std::vector<double> TranslationErrors(const Trajectory& ref, const Trajectory& est) {
  PGFF_CHECK(ref.Size() == est.Size(), "associated trajectories differ in size ({} vs {})", ref.Size(),
             est.Size());
  std::vector<double> errors(ref.Size());
  for (std::size_t i = 0; i < ref.Size(); ++i) errors[i] = (est.Position(i) - ref.Position(i)).norm();
  return errors;
}

AteResult ComputeAte(const Trajectory& ref, const Trajectory& est, Alignment alignment) {
  AteResult result;
  const std::optional<Sim3Transform> transform = ComputeAlignment(ref, est, alignment);
  if (!transform) {
    result.failure = fmt::format("{} is not determined by {} positions (fewer than 2, or all on one line)",
                                 AlignmentDescription(alignment), est.Size());
    return result;
  }
  result.alignment = *transform;
  result.errors.resize(ref.Size());  // ||T p_est - p_ref|| without a copy of the aligned estimate
  for (std::size_t i = 0; i < ref.Size(); ++i)
    result.errors[i] = (*transform * est.Position(i) - ref.Position(i)).norm();
  result.statistics = ComputeStatistics(result.errors);
  return result;
}

RpeResult ComputeRpe(const Trajectory& ref, const Trajectory& est, const RpeOptions& options) {
  PGFF_CHECK(ref.Size() == est.Size(), "associated trajectories differ in size ({} vs {})", ref.Size(),
             est.Size());
  RpeResult result;
  result.pairs = SelectPairs(options.pairs_from_reference ? ref : est, options);
  result.translation_errors_m.reserve(result.pairs.size());
  result.rotation_errors_deg.reserve(result.pairs.size());
  for (const auto& [i, j] : result.pairs) {
    const Eigen::Isometry3d Q_i_j = ref.poses[i].inverse() * ref.poses[j];
    const Eigen::Isometry3d P_i_j = est.poses[i].inverse() * est.poses[j];
    const Eigen::Isometry3d E = Q_i_j.inverse() * P_i_j;
    result.translation_errors_m.push_back(E.translation().norm());
    result.rotation_errors_deg.push_back(RotationAngleRad(E.linear()) * 180.0 / std::numbers::pi);
  }
  result.translation = ComputeStatistics(result.translation_errors_m);
  result.rotation = ComputeStatistics(result.rotation_errors_deg);
  return result;
}

}  // namespace pgff::eval

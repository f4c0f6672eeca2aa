#include "pgff/eval/kitti.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "pgff/eval/association.h"

namespace pgff::eval {

namespace {

// The devkit works on 4x4 matrices with general inverses; so does this file. KITTI ground truth is printed
// with 7 digits, so its rotations are orthonormal only to ~1e-7, and a rigid inverse (transpose) changes
// the 09 golden r_err in the 4th digit and t_err in the 7th.
using Matrices = std::vector<Eigen::Matrix4d>;

Matrices RebasedOn(const Trajectory& trajectory, const Eigen::Matrix4d& T_first) {
  const Eigen::Matrix4d T_first_inverse = T_first.inverse();
  Matrices rebased(trajectory.Size());
  for (std::size_t i = 0; i < trajectory.Size(); ++i)
    rebased[i] = T_first_inverse * trajectory.poses[i].matrix();
  return rebased;
}

std::vector<double> PathDistances(const Matrices& poses) {
  std::vector<double> distances(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    distances[i] = distances[i - 1] + (poses[i].block<3, 1>(0, 3) - poses[i - 1].block<3, 1>(0, 3)).norm();
  }
  return distances;
}

double DevkitRotationAngle(const Eigen::Matrix4d& E) {
  const double d = 0.5 * (E(0, 0) + E(1, 1) + E(2, 2) - 1.0);
  return std::acos(std::clamp(d, -1.0, 1.0));
}

struct Prepared {
  Matrices gt;                                      ///< all ground-truth frames, re-based
  Matrices est;                                     ///< all estimate frames, re-based and aligned
  std::unordered_map<long, std::size_t> est_of_id;  ///< estimate index of a frame id
};

std::vector<KittiSegmentError> SegmentErrors(const Trajectory& gt, const Prepared& data,
                                             const KittiOptions& options) {
  const std::vector<double> distances = PathDistances(data.gt);
  std::vector<KittiSegmentError> segments;
  for (std::size_t first = 0; first < gt.Size(); first += options.step_frames) {
    const auto first_est = data.est_of_id.find(FrameId(gt, first));
    if (first_est == data.est_of_id.end()) continue;
    for (const double length_m : options.segment_lengths_m) {
      // First frame farther along the path than first + length (devkit lastFrameFromSegmentLength).
      const auto last_it = std::upper_bound(distances.begin() + static_cast<std::ptrdiff_t>(first),
                                            distances.end(), distances[first] + length_m);
      if (last_it == distances.end()) continue;
      const std::size_t last = static_cast<std::size_t>(last_it - distances.begin());
      const auto last_est = data.est_of_id.find(FrameId(gt, last));
      if (last_est == data.est_of_id.end()) continue;
      const Eigen::Matrix4d delta_gt = data.gt[first].inverse() * data.gt[last];
      const Eigen::Matrix4d delta_est = data.est[first_est->second].inverse() * data.est[last_est->second];
      const Eigen::Matrix4d E = delta_est.inverse() * delta_gt;
      segments.push_back({FrameId(gt, first), FrameId(gt, last), length_m,
                          E.block<3, 1>(0, 3).norm() / length_m, DevkitRotationAngle(E) / length_m});
    }
  }
  return segments;
}

std::vector<Eigen::Vector3d> CommonPositions(const Matrices& poses, const std::vector<std::size_t>& indices) {
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(indices.size());
  for (const std::size_t i : indices) positions.push_back(poses[i].block<3, 1>(0, 3));
  return positions;
}

/// Rotation and scaled position, as the Python devkit's "7dof" alignment: [R t] [R_i s t_i].
void ApplyInPlace(const Sim3Transform& transform, Eigen::Matrix4d& pose) {
  pose.block<3, 3>(0, 0) = transform.rotation * pose.block<3, 3>(0, 0);
  pose.block<3, 1>(0, 3) = transform * Eigen::Vector3d(pose.block<3, 1>(0, 3));
}

double AteRmse(const Prepared& data, const Association& association) {
  double sum_squares = 0.0;
  for (std::size_t k = 0; k < association.Size(); ++k) {
    const Eigen::Vector3d p_gt = data.gt[association.ref_indices[k]].block<3, 1>(0, 3);
    const Eigen::Vector3d p_est = data.est[association.est_indices[k]].block<3, 1>(0, 3);
    sum_squares += (p_est - p_gt).squaredNorm();
  }
  return std::sqrt(sum_squares / static_cast<double>(association.Size()));
}

void Summarise(KittiResult& result) {
  if (result.segments.empty()) return;
  double t_sum = 0.0;
  double r_sum = 0.0;
  for (const KittiSegmentError& segment : result.segments) {
    t_sum += segment.translation_error;
    r_sum += segment.rotation_error_rad_per_m;
  }
  const double n = static_cast<double>(result.segments.size());
  result.t_err_percent = 100.0 * t_sum / n;
  result.r_err_deg_per_100m = 100.0 * (r_sum / n) * 180.0 / std::numbers::pi;
}

}  // namespace

std::string KittiOptions::Validate() const {
  if (step_frames == 0) return "step_frames must be >= 1";
  if (segment_lengths_m.empty()) return "segment_lengths_m must not be empty";
  for (const double length_m : segment_lengths_m) {
    if (!(length_m > 0.0) || !std::isfinite(length_m)) {
      return fmt::format("segment lengths must be finite and > 0, found {}", length_m);
    }
  }
  return {};
}

KittiResult EvaluateKitti(const Trajectory& gt, const Trajectory& est, const KittiOptions& options) {
  KittiResult result;
  const Association association = AssociateByFrameIds(gt, est);
  result.frames = association.Size();
  result.unmatched_frames = association.unmatched;
  if (!association.Ok()) {
    result.failure = association.failure;
    return result;
  }
  Prepared data{RebasedOn(gt, gt.poses[association.ref_indices.front()].matrix()),
                RebasedOn(est, est.poses[association.est_indices.front()].matrix()),
                {}};
  if (options.alignment != Alignment::kNone) {
    const auto transform =
        Umeyama(CommonPositions(data.est, association.est_indices),
                CommonPositions(data.gt, association.ref_indices), options.alignment == Alignment::kSim3);
    if (!transform) {
      result.failure = fmt::format("{} is not determined by {} positions",
                                   AlignmentDescription(options.alignment), association.Size());
      return result;
    }
    result.alignment = *transform;
  }
  for (Eigen::Matrix4d& pose : data.est) ApplyInPlace(result.alignment, pose);
  for (std::size_t j = 0; j < est.Size(); ++j) data.est_of_id.emplace(FrameId(est, j), j);
  result.segments = SegmentErrors(gt, data, options);
  result.ate_rmse_m = AteRmse(data, association);
  Summarise(result);
  return result;
}

}  // namespace pgff::eval

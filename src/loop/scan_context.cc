#include "pgff/loop/scan_context.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pgff/common/error.h"

namespace pgff {

Eigen::Matrix3d GravityAlignedRotation(const Eigen::Matrix3d& R_world_body) {
  // Heading of the body x axis on the horizontal plane (the y axis when x points straight up or down).
  const Eigen::Vector3d x = R_world_body.col(0);
  const Eigen::Vector3d y = R_world_body.col(1);
  const double yaw = x.head<2>().norm() > 1e-6 ? std::atan2(x.y(), x.x())
                                               : std::atan2(y.y(), y.x()) - 0.5 * std::numbers::pi;
  const Eigen::Matrix3d R_world_G = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return R_world_G.transpose() * R_world_body;
}

ScanContextDescriptor ComputeScanContext(const std::vector<Eigen::Vector3f>& points_G,
                                         const ScanContextParams& params) {
  ScanContextDescriptor d;
  d.bins = Eigen::MatrixXf::Zero(params.num_rings, params.num_sectors);
  const double ring_width = params.max_radius_m / params.num_rings;
  const double sector_width = 2.0 * std::numbers::pi / params.num_sectors;
  for (const Eigen::Vector3f& p : points_G) {
    const double range = std::hypot(double{p.x()}, double{p.y()});
    if (range >= params.max_radius_m || range < 1e-3) continue;
    const int ring = std::min(static_cast<int>(range / ring_width), params.num_rings - 1);
    const double azimuth = std::atan2(double{p.y()}, double{p.x()}) + std::numbers::pi;
    const int sector = std::min(static_cast<int>(azimuth / sector_width), params.num_sectors - 1);
    const float height = p.z() + static_cast<float>(params.height_offset_m);
    float& bin = d.bins(ring, sector);
    bin = std::max(bin, height);
  }
  d.ring_key = d.bins.rowwise().mean();
  return d;
}

namespace {

// Mean cosine distance over column pairs that are both non-empty, query column j against candidate column
// (j + shift) mod sectors; 1 when no pair is non-empty. Kim and Kim's eq 5.
double ShiftedDistance(const ScanContextDescriptor& query, const Eigen::VectorXf& query_norms,
                       const ScanContextDescriptor& candidate, const Eigen::VectorXf& candidate_norms,
                       int shift) {
  const int sectors = static_cast<int>(query.bins.cols());
  double sum = 0.0;
  int count = 0;
  for (int j = 0; j < sectors; ++j) {
    const int k = (j + shift) % sectors;
    if (query_norms[j] <= 0.0f || candidate_norms[k] <= 0.0f) continue;
    const double cosine =
        query.bins.col(j).dot(candidate.bins.col(k)) / (query_norms[j] * candidate_norms[k]);
    sum += 1.0 - cosine;
    ++count;
  }
  return count > 0 ? std::clamp(sum / count, 0.0, 1.0) : 1.0;
}

}  // namespace

ScanContextAlignment AlignScanContexts(const ScanContextDescriptor& query,
                                       const ScanContextDescriptor& candidate) {
  PGFF_CHECK(query.bins.rows() == candidate.bins.rows() && query.bins.cols() == candidate.bins.cols(),
             "Scan Context sizes differ: {}x{} vs {}x{}", query.bins.rows(), query.bins.cols(),
             candidate.bins.rows(), candidate.bins.cols());
  const int sectors = static_cast<int>(query.bins.cols());
  const Eigen::VectorXf query_norms = query.bins.colwise().norm();
  const Eigen::VectorXf candidate_norms = candidate.bins.colwise().norm();
  ScanContextAlignment best;
  for (int shift = 0; shift < sectors; ++shift) {
    const double distance = ShiftedDistance(query, query_norms, candidate, candidate_norms, shift);
    if (distance < best.distance) {
      best.distance = distance;
      best.shift_sectors = shift;
    }
  }
  // Query azimuth a (column j) sits at candidate azimuth a + shift * width: p_match = Rz(shift * width)
  // p_query.
  double yaw = best.shift_sectors * 2.0 * std::numbers::pi / sectors;
  if (yaw > std::numbers::pi) yaw -= 2.0 * std::numbers::pi;
  best.yaw_rad = yaw;
  return best;
}

void ScanContextDatabase::Add(int keyframe_id, ScanContextDescriptor descriptor) {
  PGFF_CHECK(ids_.empty() || keyframe_id > ids_.back(), "keyframe ids must increase ({} after {})",
             keyframe_id, ids_.empty() ? -1 : ids_.back());
  ids_.push_back(keyframe_id);
  descriptors_.push_back(std::move(descriptor));
}

std::vector<ScanContextCandidate> ScanContextDatabase::Query(const ScanContextDescriptor& query,
                                                             int current_keyframe_id) const {
  std::vector<ScanContextCandidate> nearest;
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (ids_[i] >= current_keyframe_id - params_.exclude_recent_keyframes) break;  // ids increase
    ScanContextCandidate c;
    c.match_keyframe = static_cast<int>(i);  // index for now, id below
    c.ring_key_distance = (descriptors_[i].ring_key - query.ring_key).norm();
    nearest.push_back(c);
  }
  const std::size_t k = std::min<std::size_t>(nearest.size(), params_.num_candidates);
  std::partial_sort(nearest.begin(), nearest.begin() + k, nearest.end(),
                    [](const auto& a, const auto& b) { return a.ring_key_distance < b.ring_key_distance; });
  nearest.resize(k);
  for (ScanContextCandidate& c : nearest) {
    const ScanContextAlignment a = AlignScanContexts(query, descriptors_[c.match_keyframe]);
    c.similarity = a.Similarity();
    c.yaw_rad = a.yaw_rad;
    c.match_keyframe = ids_[c.match_keyframe];
  }
  std::stable_sort(nearest.begin(), nearest.end(),
                   [](const auto& a, const auto& b) { return a.similarity > b.similarity; });
  return nearest;
}

}  // namespace pgff

#include "pgff/merge/session_index.h"

#include <algorithm>

#include "pgff/common/error.h"

namespace pgff::merge {

namespace {

ScanContextDescriptor DescribeInGravityFrame(const KeyframeScan& scan, const Eigen::Matrix3d& R_G_body,
                                             const ScanContextParams& params) {
  const Eigen::Matrix3f R = R_G_body.cast<float>();
  std::vector<Eigen::Vector3f> points_G;
  points_G.reserve(scan.Size());
  for (std::size_t i = 0; i < scan.Size(); ++i) points_G.push_back(R * scan.Point(i));
  return ComputeScanContext(points_G, params);
}

}  // namespace

SessionIndex::SessionIndex(const MergeSession& session, const LoopCloserParams& params,
                           const LoopVerificationParams& refinement)
    : verification_(params.verification), refinement_(refinement), database_(params.scan_context) {
  const std::size_t n = session.scans.size();
  for (std::size_t k = 0; k < n; ++k) {
    T_world_body_.push_back(session.KeyframePose(k));
    R_G_body_.push_back(GravityAlignedRotation(T_world_body_.back().linear()));
    descriptors_.push_back(DescribeInGravityFrame(session.scans[k], R_G_body_.back(), params.scan_context));
    database_.Add(static_cast<int>(k), descriptors_.back());
    std::vector<Eigen::Vector3f> points_body;
    points_body.reserve(session.scans[k].Size());
    for (std::size_t i = 0; i < session.scans[k].Size(); ++i) points_body.push_back(session.scans[k].Point(i));
    points_voxel_.push_back(VoxelDownsampleForRegistration(points_body, verification_));
    points_scan_.push_back(std::move(points_body));
  }
  query_clouds_.resize(n);
  submap_clouds_.resize(n);
  refinement_clouds_.resize(n);
}

const RegistrationCloud& SessionIndex::QueryCloud(std::size_t k) {
  PGFF_CHECK(k < Size(), "keyframe {} of {}", k, Size());
  if (!query_clouds_[k]) {
    query_clouds_[k] = std::make_unique<RegistrationCloud>(PrepareRegistrationCloud(points_voxel_[k], verification_));
    ++clouds_prepared_;
  }
  return *query_clouds_[k];
}

std::vector<Eigen::Vector3f> SessionIndex::SubmapPoints(
    std::size_t k, int radius_keyframes, const std::vector<std::vector<Eigen::Vector3f>>& points) const {
  const std::size_t radius = static_cast<std::size_t>(radius_keyframes);
  const std::size_t first = k >= radius ? k - radius : 0, last = std::min(Size() - 1, k + radius);
  std::vector<Eigen::Vector3f> points_k;
  for (std::size_t i = first; i <= last; ++i) {
    const Eigen::Isometry3f T_k_i = (T_world_body_[k].inverse() * T_world_body_[i]).cast<float>();
    for (const Eigen::Vector3f& p : points[i]) points_k.push_back(T_k_i * p);
  }
  return points_k;
}

const RegistrationCloud& SessionIndex::SubmapCloud(std::size_t k) {
  PGFF_CHECK(k < Size(), "keyframe {} of {}", k, Size());
  if (!submap_clouds_[k]) {
    submap_clouds_[k] = std::make_unique<RegistrationCloud>(PrepareRegistrationCloud(
        SubmapPoints(k, verification_.submap_radius_keyframes, points_voxel_), verification_));
    ++clouds_prepared_;
  }
  return *submap_clouds_[k];
}

const RegistrationCloud& SessionIndex::RefinementCloud(std::size_t k) {
  PGFF_CHECK(k < Size(), "keyframe {} of {}", k, Size());
  if (!refinement_clouds_[k]) {
    refinement_clouds_[k] = std::make_unique<RegistrationCloud>(PrepareRegistrationCloud(
        SubmapPoints(k, refinement_.submap_radius_keyframes, points_scan_), refinement_));
    ++refinement_clouds_prepared_;
  }
  return *refinement_clouds_[k];
}

}  // namespace pgff::merge

// One session's place-recognition and registration inputs for `pgff merge` (issue 24), each computed once
// per merge rather than once per session pair: a session is the database of some pairs and the query of
// others, and in every pair its keyframes are described and registered the same way. The descriptors and
// registration voxels of all keyframes are made up front (cheap); a keyframe's query cloud and the submap
// cloud centred on it (the expensive normal estimation, registration_cloud.h) when a verification first
// needs them. The submap is prepared as the loop closer prepares its own (LoopCloser::BuildSubmap: the
// keyframes' voxels placed by the session's poses, normals over the whole submap). The loop refinement's
// clouds (cross_session.h, RefineAcceptedLoops) are submaps of the stored keyframe scans made the same way
// at the refinement's voxel size, one per keyframe, serving as the query side of one pair and the match
// side of another.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <vector>

#include "pgff/loop/loop_closer.h"
#include "pgff/loop/registration_cloud.h"
#include "pgff/loop/scan_context.h"
#include "pgff/merge/session.h"

namespace pgff::merge {

class SessionIndex {
 public:
  /// params: the Scan Context and verification parameters every session of the merge is described with;
  /// refinement: voxel_size_m, normal_radius_m and submap_radius_keyframes of the refinement clouds
  /// (RefinementRegistration, cross_session.h).
  SessionIndex(const MergeSession& session, const LoopCloserParams& params,
               const LoopVerificationParams& refinement = {});

  std::size_t Size() const { return T_world_body_.size(); }
  const Eigen::Isometry3d& T_world_body(std::size_t k) const { return T_world_body_.at(k); }
  const Eigen::Matrix3d& R_G_body(std::size_t k) const { return R_G_body_.at(k); }
  const ScanContextDescriptor& Descriptor(std::size_t k) const { return descriptors_.at(k); }
  /// Every keyframe's descriptor, for the pairs in which this session is matched against.
  const ScanContextDatabase& Database() const { return database_; }

  /// Keyframe k's registration cloud in its body frame (PrepareRegistrationCloud of its voxels).
  const RegistrationCloud& QueryCloud(std::size_t k);
  /// The keyframes k +- submap_radius_keyframes in keyframe k's body frame, prepared as one cloud.
  const RegistrationCloud& SubmapCloud(std::size_t k);
  /// The stored keyframe scans k +- refinement.submap_radius_keyframes in keyframe k's body frame, prepared
  /// as one cloud at the refinement's voxel size.
  const RegistrationCloud& RefinementCloud(std::size_t k);
  /// Refinement clouds prepared so far.
  int RefinementCloudsPrepared() const { return refinement_clouds_prepared_; }
  /// Registration clouds prepared so far (query and submap): the work the caches saved shows against
  /// the verifications made.
  int CloudsPrepared() const { return clouds_prepared_; }

 private:
  /// The points of keyframes k +- radius placed in keyframe k's body frame by the session's poses.
  std::vector<Eigen::Vector3f> SubmapPoints(std::size_t k, int radius,
                                            const std::vector<std::vector<Eigen::Vector3f>>& points) const;

  LoopVerificationParams verification_, refinement_;
  std::vector<Eigen::Isometry3d> T_world_body_;
  std::vector<Eigen::Matrix3d> R_G_body_;
  std::vector<ScanContextDescriptor> descriptors_;
  ScanContextDatabase database_;
  std::vector<std::vector<Eigen::Vector3f>> points_voxel_;  ///< body frame, LoopVerificationParams voxels
  std::vector<std::vector<Eigen::Vector3f>> points_scan_;   ///< body frame, the stored keyframe scans
  std::vector<std::unique_ptr<RegistrationCloud>> query_clouds_, submap_clouds_, refinement_clouds_;
  int clouds_prepared_ = 0, refinement_clouds_prepared_ = 0;
};

}  // namespace pgff::merge

// A trajectory: stamped poses T_world_body, index-aligned arrays. Stamps are optional for formats
// without them (KITTI poses), in which case the frame index is the identity of a pose.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "pgff/common/time.h"

namespace pgff {

struct Trajectory {
  std::vector<TimeNs> stamps_ns;                 ///< empty or one per pose
  std::vector<Eigen::Isometry3d> poses;          ///< T_world_body
  std::vector<long> frame_ids;                   ///< empty or one per pose (KITTI "index + 12" files)

  std::size_t Size() const { return poses.size(); }
  bool Empty() const { return poses.empty(); }
  bool HasStamps() const { return !stamps_ns.empty(); }

  void Add(TimeNs stamp_ns, const Eigen::Isometry3d& T_world_body) {
    stamps_ns.push_back(stamp_ns);
    poses.push_back(T_world_body);
  }
  Eigen::Vector3d Position(std::size_t i) const { return poses[i].translation(); }
  /// Path length in metres, the sum of distances between consecutive positions.
  double PathLengthM() const;
};

}  // namespace pgff

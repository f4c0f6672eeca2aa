// Least-squares alignment of an estimated trajectory to a reference: Umeyama, "Least-squares estimation of
// transformation parameters between two point patterns", IEEE TPAMI 13(4), 1991 (eqs 34-42), on the
// positions of associated poses, as evo and the KITTI evaluation tools do.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string_view>
#include <vector>

#include "pgff/common/trajectory.h"

namespace pgff::eval {

enum class Alignment {
  kNone,  ///< poses used as they are
  kSe3,   ///< rotation + translation (6 DoF)
  kSim3,  ///< rotation + translation + scale (7 DoF), for monocular estimates
};

/// "none", "se3", "sim3".
std::string_view AlignmentName(Alignment alignment);
/// "no alignment", "SE(3) Umeyama alignment", "Sim(3) Umeyama alignment".
std::string_view AlignmentDescription(Alignment alignment);
std::optional<Alignment> ParseAlignment(std::string_view name);

/// x_ref = scale * rotation * x_est + translation.
struct Sim3Transform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return scale * (rotation * point) + translation;
  }
  /// The pose moved by the transform: orientation rotated, position transformed (evo's align()).
  Eigen::Isometry3d Apply(const Eigen::Isometry3d& T_world_body) const;
};

/// The transform minimising sum_i ||target_i - (s R source_i + t)||^2 (s = 1 unless with_scale).
/// nullopt when it is not determined: fewer than 2 points, different sizes, all source points equal, or a
/// covariance of rank < 2 (points on one line).
std::optional<Sim3Transform> Umeyama(const std::vector<Eigen::Vector3d>& source,
                                     const std::vector<Eigen::Vector3d>& target, bool with_scale);

/// The transform taking the estimate's positions onto the reference's; index-aligned (associated)
/// trajectories. Identity for Alignment::kNone; nullopt when Umeyama is not determined.
std::optional<Sim3Transform> ComputeAlignment(const Trajectory& ref, const Trajectory& est,
                                              Alignment alignment);

/// Every pose of the trajectory moved by `transform` (stamps and frame ids kept).
Trajectory Transformed(const Trajectory& trajectory, const Sim3Transform& transform);

/// Positions of all poses.
std::vector<Eigen::Vector3d> Positions(const Trajectory& trajectory);

}  // namespace pgff::eval

#include "pgff/eval/align.h"

#include <Eigen/SVD>
#include <limits>

namespace pgff::eval {

std::string_view AlignmentName(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone:
      return "none";
    case Alignment::kSe3:
      return "se3";
    case Alignment::kSim3:
      return "sim3";
  }
  return "?";
}

std::string_view AlignmentDescription(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone:
      return "no alignment";
    case Alignment::kSe3:
      return "SE(3) Umeyama alignment";
    case Alignment::kSim3:
      return "Sim(3) Umeyama alignment";
  }
  return "?";
}

std::optional<Alignment> ParseAlignment(std::string_view name) {
  if (name == "none") return Alignment::kNone;
  if (name == "se3") return Alignment::kSe3;
  if (name == "sim3") return Alignment::kSim3;
  return std::nullopt;
}

Eigen::Isometry3d Sim3Transform::Apply(const Eigen::Isometry3d& T_world_body) const {
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.linear() = rotation * T_world_body.linear();
  moved.translation() = *this * T_world_body.translation();
  return moved;
}

std::optional<Sim3Transform> Umeyama(const std::vector<Eigen::Vector3d>& source,
                                     const std::vector<Eigen::Vector3d>& target, bool with_scale) {
  const std::size_t n = source.size();
  if (n < 2 || target.size() != n) return std::nullopt;
  const double inv_n = 1.0 / static_cast<double>(n);
  Eigen::Vector3d mean_source = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_target = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean_source += source[i];
    mean_target += target[i];
  }
  mean_source *= inv_n;
  mean_target *= inv_n;
  double variance_source = 0.0;                          // sigma_x^2, eq (36)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // Sigma_xy, eq (38)
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d ds = source[i] - mean_source;
    variance_source += ds.squaredNorm();
    covariance += (target[i] - mean_target) * ds.transpose();
  }
  variance_source *= inv_n;
  covariance *= inv_n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d& d = svd.singularValues();
  if (!(variance_source > 0.0) || !(d(1) > std::numeric_limits<double>::epsilon() * d(0)))
    return std::nullopt;
  Eigen::Vector3d s = Eigen::Vector3d::Ones();  // S of eq (39)
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2) = -1.0;
  Sim3Transform transform;
  transform.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();           // eq (40)
  transform.scale = with_scale ? d.dot(s) / variance_source : 1.0;                           // eq (42)
  transform.translation = mean_target - transform.scale * transform.rotation * mean_source;  // eq (41)
  return transform;
}

std::optional<Sim3Transform> ComputeAlignment(const Trajectory& ref, const Trajectory& est,
                                              Alignment alignment) {
  if (alignment == Alignment::kNone) return Sim3Transform{};
  return Umeyama(Positions(est), Positions(ref), alignment == Alignment::kSim3);
}

Trajectory Transformed(const Trajectory& trajectory, const Sim3Transform& transform) {
  Trajectory moved = trajectory;
  for (Eigen::Isometry3d& T_world_body : moved.poses) T_world_body = transform.Apply(T_world_body);
  return moved;
}

std::vector<Eigen::Vector3d> Positions(const Trajectory& trajectory) {
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(trajectory.Size());
  for (const Eigen::Isometry3d& T_world_body : trajectory.poses)
    positions.push_back(T_world_body.translation());
  return positions;
}

}  // namespace pgff::eval

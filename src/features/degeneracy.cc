#include "pgff/features/degeneracy.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace pgff {

GeometricInformation ScanGeometricInformation(const std::vector<Eigen::Vector3d>& points_imu,
                                              const SurpriseResult& surprise, const std::vector<double>& weights,
                                              const Eigen::Matrix3d& R_world_imu, const DegeneracyParams& params) {
  GeometricInformation info;
  if (surprise.normals.size() != points_imu.size()) return info;
  // Sequential sums in index order: the same bytes whatever the threads.
  for (std::size_t i = 0; i < points_imu.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (w <= 0.0 || surprise.descriptors[i][1] < params.min_planarity) continue;
    const Eigen::Vector3d& n = surprise.normals[i];
    const Eigen::Vector3d r = points_imu[i].cross(n);  // the IEKF's rotation row: -(n^T [p]x) = (p x n)^T
    const Eigen::Vector3d t = R_world_imu * n;
    info.rotation.noalias() += w * r * r.transpose();
    info.translation.noalias() += w * t * t.transpose();
    ++info.planar_points;
  }
  return info;
}

Eigen::Matrix3d WeakDirectionMap(const Eigen::Matrix3d& information, double weak_ratio, Eigen::Vector3d* scales) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(information);
  const double l_max = eig.eigenvalues().maxCoeff();
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (l_max > 0.0) {
    for (int j = 0; j < 3; ++j) {
      const double l = std::max(0.0, eig.eigenvalues()[j]);
      s[j] = std::min(1.0, l / (weak_ratio * l_max));
    }
  }
  if (scales != nullptr) *scales = s;
  return eig.eigenvectors() * s.asDiagonal() * eig.eigenvectors().transpose();
}

DegeneracyMap MakeDegeneracyMap(const GeometricInformation& info, double weak_ratio) {
  DegeneracyMap map;
  if (info.planar_points == 0) return map;
  Eigen::Vector3d s_rot, s_trans;
  map.T.topLeftCorner<3, 3>() = WeakDirectionMap(info.rotation, weak_ratio, &s_rot);
  map.T.bottomRightCorner<3, 3>() = WeakDirectionMap(info.translation, weak_ratio, &s_trans);
  map.min_scale = std::min(s_rot.minCoeff(), s_trans.minCoeff());
  return map;
}

}  // namespace pgff

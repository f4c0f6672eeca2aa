// Degeneracy-aware information (issue 22; DegeneracyParams in features/params.h): which pose directions
// the scan's own geometry constrains, and the map T applied to the update's point-to-plane information.
//
// The geometric information of a scan, from each planar point's eq-3 normal n (IMU frame) at the prior
// attitude R, weighted by its PGFF weight w, in the IEKF's error-state blocks (iekf.h):
//   rotation (body dtheta):  I_rr = sum w (p x n)(p x n)^T,   translation (world dp):  I_tt = sum w (R n)(R n)^T.
// Each block is split by its eigenvectors u_j (eigenvalues l_j, largest l_max); T is block-diagonal, per
// block Q = sum_j s_j u_j u_j^T with s_j = min(1, l_j / (rho l_max)): 1 where the geometry constrains the
// direction, falling linearly to 0 below rho l_max (a ramp, not a switch: the update changes
// continuously with the scene). The update uses T H^T Omega H T and T H^T Omega z: each
// point's Jacobian row h becomes h T, so its information in a weak direction shrinks (by s^2) and is not
// redistributed to the other directions, which the prior then carries (Zhang, Kaess and Singh, ICRA 2016,
// "On degeneracy of optimization-based state estimation problems", remap the solution the same way).
// Why the scan's normals rather than the update's own H^T Omega H: the map planes the update fits to
// grazing floors and ceilings are line-like and tilted (15 deg measured in the tunnel), so the update's
// information looks well conditioned (axis eigenvalue a third of the largest) exactly where the geometry
// has none; the scan's k = 20 neighbourhoods span two rings and give the true, flat normal.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pgff/features/params.h"
#include "pgff/features/surprise.h"

namespace pgff {

using InformationMap = Eigen::Matrix<double, 6, 6>;  ///< T of the header, over [dtheta, dp]

struct GeometricInformation {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Zero();     ///< I_rr (body dtheta), m^2 per unit weight
  Eigen::Matrix3d translation = Eigen::Matrix3d::Zero();  ///< I_tt (world dp), per unit weight
  std::size_t planar_points = 0;                          ///< points whose normal counted
};

/// I_rr and I_tt of the points with planarity (descriptor a_2D) >= min_planarity.
GeometricInformation ScanGeometricInformation(const std::vector<Eigen::Vector3d>& points_imu,
                                              const SurpriseResult& surprise, const std::vector<double>& weights,
                                              const Eigen::Matrix3d& R_world_imu, const DegeneracyParams& params);

/// Q of one block (see the header); the scale of each eigen-direction in `scales` (ascending eigenvalues).
Eigen::Matrix3d WeakDirectionMap(const Eigen::Matrix3d& information, double weak_ratio, Eigen::Vector3d* scales = nullptr);

struct DegeneracyMap {
  InformationMap T = InformationMap::Identity();
  double min_scale = 1.0;  ///< smallest s_j over both blocks (1: nothing weak)
};

/// T = blockdiag(Q_rot, Q_trans); identity when no point is planar.
DegeneracyMap MakeDegeneracyMap(const GeometricInformation& info, double weak_ratio);

}  // namespace pgff

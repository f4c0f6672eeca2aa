// Geometric surprise prior, paper section 3.2 (eqs 3-10): per point, the eigenvalue descriptor of its
// k-NN covariance, its KL divergence from the Gaussian-weighted regional mean descriptor over voxels of
// delta_v within r_v voxels, and the weight w_S = 1 + alpha_S S.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pgff/features/params.h"

namespace pgff {

/// a = [a_1D, a_2D, a_3D] (eqs 4-6): linearity, planarity, scatterness; they sum to 1 (up to epsilon).
using Descriptor = Eigen::Vector3d;

/// Eqs 3-6 from the neighbourhood covariance's eigenvalues l1 >= l2 >= l3 >= 0.
Descriptor DescriptorFromEigenvalues(double l1, double l2, double l3, double epsilon);

/// Eq 7: S = sum_d a_d log(a_d / (abar_d + eps)), with 0 log 0 = 0. The epsilon in the denominator can
/// make S slightly negative when a ~ abar; S is clamped at 0 so that "no surprise" is exactly 0.
double KlSurprise(const Descriptor& a, const Descriptor& abar, double epsilon);

struct SurpriseResult {
  std::vector<Descriptor> descriptors;  ///< a_i, index-aligned with the input points
  std::vector<Descriptor> regional;     ///< abar_R(i) (eq 9)
  std::vector<double> surprise;         ///< S_i >= 0 (eq 7)
  std::vector<double> weight;           ///< w_S = 1 + alpha_S S_i (eq 10)
  /// Unit normal (smallest eigenvector) of each point's eq-3 covariance, zero for isolated points; filled
  /// only when asked for (the degeneracy-aware information, degeneracy.h).
  std::vector<Eigen::Vector3d> normals;
  std::size_t points_without_neighbours = 0;  ///< fewer than 3 neighbours: a = (0, 0, 1)/..., S = 0
  /// neighbourhood = map only: points whose own map voxel is empty (their descriptor comes from the
  /// adjacent voxels' map points; surprise_map.h).
  std::size_t points_outside_map_voxels = 0;
};

/// Computes eqs 3-10 for every point of one scan (any frame: descriptors are rigid-motion invariant).
/// Neighbours are the scan's own points (k nearest within neighbour_radius_m). with_normals also fills
/// SurpriseResult::normals (an eigenvector solve instead of eigenvalues only). neighbourhood = map needs the
/// odometry's map: use MapSurprise (surprise_map.h); here it is a bug (checked).
SurpriseResult ComputeSurprise(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& params,
                               bool with_normals = false);

}  // namespace pgff

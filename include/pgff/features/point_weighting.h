// The hook through which feature weighting enters the update: per-point weights w_i >= 0 for eq (26),
// computed from the PRIOR state and covariance before the update (paper eq 2: causal consistency).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pgff/common/nav_state.h"
#include "pgff/common/scan.h"
#include "pgff/features/degeneracy.h"
#include "pgff/features/weighting_diagnostics.h"
#include "pgff/imu/state_layout.h"
#include "pgff/map/local_map.h"

namespace pgff {

class PointWeighting {
 public:
  virtual ~PointWeighting() = default;
  /// Weights index-aligned with points_imu (IMU frame at the scan end); fills diag.
  virtual std::vector<double> Compute(const std::vector<Eigen::Vector3d>& points_imu, const NavState& prior,
                                      const state::Cov& P_prior, const LocalMap& map,
                                      WeightingDiagnostics& diag) = 0;
  /// S, C, w of the last Compute (for figures and the map).
  virtual const PointWeights& LastWeights() const = 0;
  /// The map T the update applies to its information (degeneracy.h) after the last Compute, or null for
  /// none (the paper's update).
  virtual const InformationMap* LastInformationMap() const { return nullptr; }
};

}  // namespace pgff

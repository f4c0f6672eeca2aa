// Graduated non-convexity (Yang, Antonante, Tzoumas, Carlone 2020) inside the IEKF iterations: every
// iteration reweights the residuals with the current surrogate of the robust loss and moves the control
// parameter mu one step towards the non-convex loss. Combined multiplicatively with external weights
// (PGFF), so `pgff-gnc` = PGFF weights x GNC weights.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pgff/odometry/params.h"

namespace pgff {

class GncReweighting {
 public:
  explicit GncReweighting(const GncParams& params) : params_(params) {}

  /// Starts a new frame: mu is initialised from the largest residual (Yang et al. Remark 5):
  /// TLS mu_0 = c^2 / (2 r_max^2 - c^2) (made >= 1e-3), Geman-McClure mu_0 = 2 r_max^2 / c^2.
  void Reset(const std::vector<double>& residuals_m);
  /// Weights for the residuals at the current mu, then one continuation step of mu.
  std::vector<double> WeightsAndStep(const std::vector<double>& residuals_m);
  double mu() const { return mu_; }
  /// True once mu has reached the loss it approximates (TLS: large mu; GM: mu = 1).
  bool Converged() const;

  /// The closed-form weight of one residual at control parameter mu (eqs 14 and 12 of Yang et al.).
  static double TlsWeight(double r, double c, double mu);
  static double GemanMcClureWeight(double r, double c, double mu);

 private:
  GncParams params_;
  double mu_ = 1.0;
};

/// GNC's weights depend on r / c only, so a point's own bound c_k = sqrt(c^2 + (kappa range_k)^2)
/// (GncParams::noise_bound_per_range = kappa) enters as the residual r_k c / c_k. kappa = 0: r unchanged
/// (ranges_m is then not read and may be empty).
std::vector<double> RangeScaledResiduals(const std::vector<double>& residuals_m,
                                         const std::vector<double>& ranges_m, const GncParams& params);

/// The information guard (GncParams::guard_min_retained). H_0, z_0: the pose block of one iteration's
/// normal equations without the GNC weights; H_g, z_g: with them (H_g <= H_0, since GNC weights are at
/// most 1). The generalised eigenvectors u_i of (H_g, H_0) (H_g u = r H_0 u, U^T H_0 U = I) diagonalise
/// both, so r_i is the share of the information GNC keeps along u_i, whatever the units of rotation and
/// translation. Where r_i < min_retained the unweighted equations replace the weighted ones along u_i:
///   H_g += H_0 u_i (1 - r_i) u_i^T H_0,   z_g += H_0 u_i u_i^T (z_0 - z_g),
/// which leaves the other directions as they were (both matrices are diagonal in the basis U). Returns
/// how many directions were restored (0 when H_0 has no information).
int GuardWeakDirections(const Eigen::Matrix<double, 6, 6>& H_0, const Eigen::Matrix<double, 6, 1>& z_0,
                        double min_retained, Eigen::Matrix<double, 6, 6>& H_g,
                        Eigen::Matrix<double, 6, 1>& z_g);

}  // namespace pgff

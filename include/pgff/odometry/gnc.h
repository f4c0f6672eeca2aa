// Graduated non-convexity (Yang, Antonante, Tzoumas, Carlone 2020) inside the IEKF iterations: every
// iteration reweights the residuals with the current surrogate of the robust loss and moves the control
// parameter mu one step towards the non-convex loss. Combined multiplicatively with external weights
// (PGFF), so `pgff-gnc` = PGFF weights x GNC weights.
#pragma once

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

}  // namespace pgff

#include "pgff/odometry/gnc.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace pgff {

namespace {
constexpr double kTlsMuConverged = 1e4;  // TLS surrogate is within 1e-4 of the TLS loss
// H_0 is regularised by this share of its trace so that a direction without any information (a
// degenerate scan) does not break the Cholesky factor of the generalised eigenproblem.
constexpr double kGuardRegularisation = 1e-12;
}

double GncReweighting::TlsWeight(double r, double c, double mu) {
  const double r2 = r * r, c2 = c * c;
  if (r2 >= (mu + 1.0) / mu * c2) return 0.0;
  if (r2 <= mu / (mu + 1.0) * c2) return 1.0;
  return c / std::abs(r) * std::sqrt(mu * (mu + 1.0)) - mu;
}

double GncReweighting::GemanMcClureWeight(double r, double c, double mu) {
  const double mc2 = mu * c * c;
  const double w = mc2 / (r * r + mc2);
  return w * w;
}

void GncReweighting::Reset(const std::vector<double>& residuals_m) {
  double r_max = 0.0;
  for (double r : residuals_m) r_max = std::max(r_max, std::abs(r));
  const double c = params_.noise_bound_m;
  if (params_.loss == GncLoss::kTls) {
    const double denominator = 2.0 * r_max * r_max - c * c;
    mu_ = denominator > 0 ? std::max(1e-3, c * c / denominator) : kTlsMuConverged;
  } else {
    mu_ = std::max(1.0, 2.0 * r_max * r_max / (c * c));
  }
}

std::vector<double> GncReweighting::WeightsAndStep(const std::vector<double>& residuals_m) {
  std::vector<double> weights(residuals_m.size());
  const double c = params_.noise_bound_m;
  const bool tls = params_.loss == GncLoss::kTls;
  for (std::size_t i = 0; i < residuals_m.size(); ++i) {
    weights[i] = tls ? TlsWeight(residuals_m[i], c, mu_) : GemanMcClureWeight(residuals_m[i], c, mu_);
  }
  mu_ = tls ? std::min(kTlsMuConverged, mu_ * params_.mu_step) : std::max(1.0, mu_ / params_.mu_step);
  return weights;
}

bool GncReweighting::Converged() const {
  return params_.loss == GncLoss::kTls ? mu_ >= kTlsMuConverged : mu_ <= 1.0;
}

std::vector<double> RangeScaledResiduals(const std::vector<double>& residuals_m,
                                         const std::vector<double>& ranges_m, const GncParams& params) {
  std::vector<double> out = residuals_m;
  const double kappa = params.noise_bound_per_range, c = params.noise_bound_m;
  if (kappa <= 0.0) return out;
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] *= c / std::sqrt(c * c + kappa * kappa * ranges_m[k] * ranges_m[k]);
  return out;
}

int GuardWeakDirections(const Eigen::Matrix<double, 6, 6>& H_0, const Eigen::Matrix<double, 6, 1>& z_0,
                        double min_retained, Eigen::Matrix<double, 6, 6>& H_g,
                        Eigen::Matrix<double, 6, 1>& z_g) {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  const double trace = H_0.trace();
  if (min_retained <= 0.0 || !(trace > 0.0)) return 0;
  const Mat6 B = H_0 + kGuardRegularisation * trace * Mat6::Identity();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat6> eig(H_g, B,
                                                           Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (eig.info() != Eigen::Success) return 0;
  const Mat6& U = eig.eigenvectors();  // U^T B U = I
  Mat6 H_add = Mat6::Zero();
  Eigen::Matrix<double, 6, 1> z_add = Eigen::Matrix<double, 6, 1>::Zero();
  int restored = 0;
  for (int i = 0; i < 6; ++i) {
    const double retained = eig.eigenvalues()(i);
    if (retained >= min_retained) continue;
    const Eigen::Matrix<double, 6, 1> Bu = B * U.col(i);
    H_add.noalias() += (1.0 - std::max(0.0, retained)) * Bu * Bu.transpose();
    z_add.noalias() += Bu * U.col(i).dot(z_0 - z_g);
    ++restored;
  }
  H_g += H_add;
  z_g += z_add;
  return restored;
}

}  // namespace pgff

#include "pgff/odometry/iekf.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "pgff/lie/so3.h"
#include "pgff/odometry/gnc.h"

namespace pgff {

namespace {

static_assert(state::kRot == 0 && state::kPos == 3, "the pose block [dtheta, dp] must lead the error state");
constexpr int kMinCorrespondences = 10;

// Gauss-Newton normal equations of one iteration in the tangent space at the iterate x_k.
struct NormalEquations {
  Eigen::Matrix<double, 6, 6> HtOmegaH = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> HtOmegaz = Eigen::Matrix<double, 6, 1>::Zero();
};

NormalEquations Accumulate(const std::vector<PlaneResidual>& residuals, const std::vector<double>& weights,
                           double information) {
  NormalEquations ne;
  for (std::size_t k = 0; k < residuals.size(); ++k) {
    const double omega = information * weights[k];
    if (omega <= 0.0) continue;
    const auto& h = residuals[k].H_pose;
    ne.HtOmegaH.noalias() += omega * h.transpose() * h;
    ne.HtOmegaz.noalias() += omega * h.transpose() * residuals[k].residual_m;
  }
  return ne;
}

double ConditionNumber(const Eigen::Matrix<double, 6, 6>& A) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(A, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

// J with (x_k [+] d) [-] x_hat ~= (x_k [-] x_hat) + J d: identity but for the rotation block, Jr^-1.
state::Cov BoxminusJacobian(const state::Vec& dx) {
  state::Cov J = state::Cov::Identity();
  J.block<3, 3>(state::kRot, state::kRot) = lie::RightJacobianInverseSO3(dx.segment<3>(state::kRot));
  return J;
}

}  // namespace

IteratedEkf::IteratedEkf(const IekfParams& params, const GncParams& gnc_params, bool use_gnc)
    : params_(params), gnc_params_(gnc_params), use_gnc_(use_gnc) {}

std::vector<PlaneResidual> IteratedEkf::Correspondences(const NavState& x,
                                                        const std::vector<Eigen::Vector3d>& points_imu,
                                                        const LocalMap& map) const {
  std::vector<Eigen::Vector3d> points_world(points_imu.size());
  for (std::size_t i = 0; i < points_imu.size(); ++i)
    points_world[i] = x.R_world_imu * points_imu[i] + x.p_world_imu;
  // The plane fits are the update's cost (k-NN per point): in parallel, identical whatever the threads.
  const std::vector<PlaneFit> planes = map.FitPlanes(points_world, params_.plane_threshold_m);
  std::vector<PlaneResidual> out;
  out.reserve(points_imu.size());
  for (std::size_t i = 0; i < points_imu.size(); ++i) {
    const Eigen::Vector3d& p_imu = points_imu[i];
    const Eigen::Vector3d& p_world = points_world[i];
    const PlaneFit& plane = planes[i];
    if (!plane.valid) continue;
    const double r = plane.normal_world.dot(p_world) + plane.offset;
    if (std::abs(r) * params_.max_residual_range_factor >= std::sqrt(p_imu.norm())) continue;
    PlaneResidual pr;
    pr.point_index = static_cast<int>(i);
    pr.residual_m = r;
    // r(R Exp(dtheta) p + p + dp) = r - n^T R [p]x dtheta + n^T dp.
    pr.H_pose.head<3>() = -(plane.normal_world.transpose() * x.R_world_imu * lie::Hat(p_imu));
    pr.H_pose.tail<3>() = plane.normal_world.transpose();
    out.push_back(pr);
  }
  return out;
}

IekfResult IteratedEkf::Update(const NavState& prior, const state::Cov& P_prior,
                               const std::vector<Eigen::Vector3d>& points_imu,
                               const std::vector<double>& weights, const LocalMap& map,
                               const InformationMap* information_map) const {
  PGFF_CHECK(weights.empty() || weights.size() == points_imu.size(), "{} weights for {} points",
             weights.size(), points_imu.size());
  const double information = 1.0 / (params_.point_noise_std_m * params_.point_noise_std_m);
  const int max_iterations =
      use_gnc_ ? std::max(params_.max_iterations, gnc_params_.max_steps) : params_.max_iterations;
  GncReweighting gnc(gnc_params_);
  const bool range_scaled_bound = use_gnc_ && gnc_params_.noise_bound_per_range > 0.0;
  IekfResult result;
  NavState x = prior;
  state::Cov P_k = P_prior;
  Eigen::Matrix<double, 6, 6> last_HtOmegaH = Eigen::Matrix<double, 6, 6>::Zero();
  for (int it = 0; it < max_iterations; ++it) {
    const std::vector<PlaneResidual> residuals = Correspondences(x, points_imu, map);
    result.iterations = it + 1;
    result.num_correspondences = static_cast<int>(residuals.size());
    if (result.num_correspondences < kMinCorrespondences) {
      result.degenerate = true;
      break;
    }
    std::vector<double> w(residuals.size());
    std::vector<double> r(residuals.size());
    // GNC's range-scaled bound only: from the IMU origin, the LiDAR's up to the extrinsic offset.
    std::vector<double> ranges_m(range_scaled_bound ? residuals.size() : 0);
    double sum_abs = 0.0;
    for (std::size_t k = 0; k < residuals.size(); ++k) {
      w[k] = weights.empty() ? 1.0 : weights[residuals[k].point_index];
      r[k] = residuals[k].residual_m;
      if (range_scaled_bound) ranges_m[k] = points_imu[residuals[k].point_index].norm();
      sum_abs += std::abs(r[k]);
    }
    result.mean_abs_residual_m = sum_abs / residuals.size();
    NormalEquations ne_unweighted;  // without the GNC weights, for the guard
    if (use_gnc_) {
      const std::vector<double> r_scaled = RangeScaledResiduals(r, ranges_m, gnc_params_);
      if (it == 0) gnc.Reset(r_scaled);
      if (gnc_params_.guard_min_retained > 0.0) ne_unweighted = Accumulate(residuals, w, information);
      const std::vector<double> g = gnc.WeightsAndStep(r_scaled);
      for (std::size_t k = 0; k < w.size(); ++k) w[k] *= g[k];
    }
    NormalEquations ne = Accumulate(residuals, w, information);
    if (use_gnc_) {
      result.gnc_guarded_directions =
          std::max(result.gnc_guarded_directions,
                   GuardWeakDirections(ne_unweighted.HtOmegaH, ne_unweighted.HtOmegaz,
                                       gnc_params_.guard_min_retained, ne.HtOmegaH, ne.HtOmegaz));
    }
    if (information_map != nullptr) {  // degeneracy.h: the rows h T (T is symmetric)
      ne.HtOmegaH = *information_map * ne.HtOmegaH * *information_map;
      ne.HtOmegaz = *information_map * ne.HtOmegaz;
    }
    last_HtOmegaH = ne.HtOmegaH;
    // Prior in the tangent at x: dx = x [-] x_hat, P_k = J^-1 P J^-T (FAST-LIO2's A-matrix correction).
    const state::Vec dx = Boxminus(x, prior);
    const state::Cov J_inv = BoxminusJacobian(dx).inverse();
    P_k = J_inv * P_prior * J_inv.transpose();
    const state::Cov P_k_inv = P_k.inverse();
    state::Cov A = P_k_inv;
    A.topLeftCorner<6, 6>() += ne.HtOmegaH;  // the pose block is first in the layout (kRot, kPos)
    state::Vec b = -(P_k_inv * (J_inv * dx));
    b.head<6>() -= ne.HtOmegaz;
    const Eigen::LDLT<state::Cov> ldlt(A);
    const state::Vec delta = ldlt.solve(b);
    x = Boxplus(x, delta);
    result.covariance = ldlt.solve(state::Cov::Identity());
    if (delta.cwiseAbs().maxCoeff() < params_.convergence_eps && (!use_gnc_ || gnc.Converged())) {
      result.converged = true;
      break;
    }
  }
  result.state = x;
  if (result.degenerate) result.covariance = P_prior;
  result.condition_number = ConditionNumber(last_HtOmegaH);
  return result;
}

}  // namespace pgff

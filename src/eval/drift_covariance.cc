#include "pgff/eval/drift_covariance.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"
#include "pgff/lie/so3.h"

namespace pgff::eval {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// log N(e; 0, S) without the constant; -inf when S is not positive definite.
double LogLikelihood(const Eigen::Matrix<double, 6, 1>& e, const PoseCovariance6& S) {
  const Eigen::LLT<PoseCovariance6> llt(S);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  const Eigen::Matrix<double, 6, 1> z = llt.matrixL().solve(e);
  const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  return -0.5 * (z.squaredNorm() + log_det);
}

// What the fit needs of one run: anchored errors, and the filter covariance and drift basis in the anchored
// world, so that S(q_rot, q_pos) = P + q_rot A + q_pos B is a sum.
struct PreparedRun {
  std::vector<Eigen::Matrix<double, 6, 1>> errors;
  std::vector<PoseCovariance6> P, A, B;
};

PreparedRun Prepare(const DriftFitRun& run) {
  PGFF_CHECK(run.ref.Size() == run.est.Size() && run.est.Size() == run.filter.size(),
             "drift fit needs aligned inputs: {} reference poses, {} estimates, {} covariances",
             run.ref.Size(), run.est.Size(), run.filter.size());
  const AnchoredPoseErrors anchored = ComputeAnchoredPoseErrors(run.ref, run.est);
  const DriftBasis basis = AccumulateDriftBasis(run.est, run.filter.front());
  PreparedRun p;
  p.errors = anchored.errors;
  for (std::size_t k = 0; k < run.filter.size(); ++k) {
    p.P.push_back(AnchorCovariance(run.filter[k] + basis.initial[k], anchored.R_align));
    p.A.push_back(AnchorCovariance(basis.rotation[k], anchored.R_align));
    p.B.push_back(AnchorCovariance(basis.position[k], anchored.R_align));
  }
  return p;
}

double TotalLogLikelihood(const std::vector<PreparedRun>& runs, double q_rot, double q_pos) {
  double sum = 0.0;
  for (const PreparedRun& r : runs) {
    for (std::size_t k = 1; k < r.errors.size(); ++k) {  // pose 0 is the anchor: no error, no drift
      sum += LogLikelihood(r.errors[k], r.P[k] + q_rot * r.A[k] + q_pos * r.B[k]);
    }
  }
  return sum;
}

}  // namespace

ValidationErrors DriftModelParams::Validate() const {
  ValidationErrors e;
  Require(e, rot_sigma_deg_per_sqrt_m >= 0.0, "rot_sigma_deg_per_sqrt_m",
          fmt::format("must be >= 0 (got {})", rot_sigma_deg_per_sqrt_m));
  Require(e, pos_sigma_m_per_sqrt_m >= 0.0, "pos_sigma_m_per_sqrt_m",
          fmt::format("must be >= 0 (got {})", pos_sigma_m_per_sqrt_m));
  return e;
}

PoseCovariance6 TiltCovariance(const PoseCovariance6& P, const Eigen::Matrix3d& R_world_body) {
  // Body-frame rotation error d -> world R d; keep the world x, y components, back to the body frame.
  const Eigen::Matrix3d tilt_world = Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();
  const Eigen::Matrix3d Pi = R_world_body.transpose() * tilt_world * R_world_body;
  PoseCovariance6 C = PoseCovariance6::Zero();
  C.block<3, 3>(0, 0) = Pi * P.block<3, 3>(0, 0) * Pi.transpose();
  return C;
}

DriftBasis AccumulateDriftBasis(const Trajectory& est, const PoseCovariance6& P_first) {
  DriftBasis basis;
  PoseCovariance6 A = PoseCovariance6::Zero(), B = PoseCovariance6::Zero(), C = PoseCovariance6::Zero();
  if (est.Size() > 0) C = TiltCovariance(P_first, est.poses[0].linear());
  for (std::size_t k = 0; k < est.Size(); ++k) {
    if (k > 0) {
      const Eigen::Isometry3d& T_prev = est.poses[k - 1];
      const Eigen::Isometry3d dT = T_prev.inverse(Eigen::Isometry) * est.poses[k];
      const double ds_m = dT.translation().norm();
      // F of the header's recursion: [dR^T, 0; -R_{k-1} [dp]x, I].
      PoseCovariance6 F = PoseCovariance6::Identity();
      F.block<3, 3>(0, 0) = dT.linear().transpose();
      F.block<3, 3>(3, 0) = -T_prev.linear() * lie::Hat(dT.translation());
      A = F * A * F.transpose();
      B = F * B * F.transpose();
      C = F * C * F.transpose();
      A.block<3, 3>(0, 0) += ds_m * Eigen::Matrix3d::Identity();
      B.block<3, 3>(3, 3) += ds_m * Eigen::Matrix3d::Identity();
    }
    basis.initial.push_back(C);
    basis.rotation.push_back(A);
    basis.position.push_back(B);
  }
  return basis;
}

std::vector<PoseCovariance6> WorldCovariances(const std::vector<PoseCovariance6>& filter,
                                              const DriftBasis& basis, const DriftModelParams& rates) {
  PGFF_CHECK(filter.size() == basis.rotation.size(), "{} covariances but a drift basis of {} poses",
             filter.size(), basis.rotation.size());
  const double sigma_rot_rad = rates.rot_sigma_deg_per_sqrt_m * kDegToRad;
  const double q_rot = sigma_rot_rad * sigma_rot_rad;
  const double q_pos = rates.pos_sigma_m_per_sqrt_m * rates.pos_sigma_m_per_sqrt_m;
  std::vector<PoseCovariance6> out;
  out.reserve(filter.size());
  for (std::size_t k = 0; k < filter.size(); ++k) {
    out.push_back(filter[k] + basis.initial[k] + q_rot * basis.rotation[k] + q_pos * basis.position[k]);
  }
  return out;
}

std::vector<PoseCovariance6> WorldCovariances(const Trajectory& est,
                                              const std::vector<PoseCovariance6>& filter,
                                              const DriftModelParams& rates) {
  if (filter.empty()) return {};
  return WorldCovariances(filter, AccumulateDriftBasis(est, filter.front()), rates);
}

DriftFit FitDriftModel(const std::vector<DriftFitRun>& runs) {
  std::vector<PreparedRun> prepared;
  std::size_t poses = 0;
  for (const DriftFitRun& run : runs) {
    if (run.est.Size() < 2) continue;
    prepared.push_back(Prepare(run));
    poses += run.est.Size() - 1;
  }
  if (prepared.empty())
    throw InputError("drift fit: no run has two or more poses matched to the ground truth");
  // Log grid over the sigmas (deg/sqrt(m) and m/sqrt(m)), then a finer grid around the best cell.
  double best_log_rot = -5.0, best_log_pos = -6.0, step = 0.25;
  double best = -std::numeric_limits<double>::infinity();
  const auto search = [&](double lo_rot, double hi_rot, double lo_pos, double hi_pos, double h) {
    for (double lr = lo_rot; lr <= hi_rot + 1e-9; lr += h) {
      for (double lp = lo_pos; lp <= hi_pos + 1e-9; lp += h) {
        const double sr = std::pow(10.0, lr) * kDegToRad, sp = std::pow(10.0, lp);
        const double ll = TotalLogLikelihood(prepared, sr * sr, sp * sp);
        if (ll > best) {
          best = ll;
          best_log_rot = lr;
          best_log_pos = lp;
        }
      }
    }
  };
  search(-5.0, 0.0, -6.0, -1.0, step);
  for (int level = 0; level < 2; ++level) {
    const double r = best_log_rot, p = best_log_pos;
    search(r - step, r + step, p - step, p + step, step / 5.0);
    step /= 5.0;
  }
  DriftFit fit;
  fit.rates.rot_sigma_deg_per_sqrt_m = std::pow(10.0, best_log_rot);
  fit.rates.pos_sigma_m_per_sqrt_m = std::pow(10.0, best_log_pos);
  fit.log_likelihood = best;
  fit.poses = poses;
  for (const DriftFitRun& run : runs) {
    if (run.est.Size() < 2) {
      fit.nees_mean.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const std::vector<PoseCovariance6> world = WorldCovariances(run.est, run.filter, fit.rates);
    fit.nees_mean.push_back(ComputeAnchoredPoseNees(run.ref, run.est, world).mean);
  }
  return fit;
}

}  // namespace pgff::eval

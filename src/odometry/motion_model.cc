#include "pgff/odometry/motion_model.h"

#include <algorithm>

#include "pgff/common/error.h"
#include "pgff/lie/se3.h"
#include "pgff/lie/so3.h"

namespace pgff {

ValidationErrors MotionModelParams::Validate() const {
  ValidationErrors e;
  RequirePositive(e, sigma_position_m_per_sqrt_s, "sigma_position_m_per_sqrt_s");
  RequirePositive(e, sigma_rotation_rad_per_sqrt_s, "sigma_rotation_rad_per_sqrt_s");
  RequirePositive(e, initial_sigma_position_m, "initial_sigma_position_m");
  RequirePositive(e, initial_sigma_rotation_rad, "initial_sigma_rotation_rad");
  RequireInRange(e, gravity_mps2, 9.0, 10.5, "gravity_mps2");
  return e;
}

namespace {

constexpr int kDeskewSteps = 10;  // in-sweep pose samples (each one exact on the constant twist)
constexpr double kNsPerS = 1e9;

state::Cov InertBlocks() {
  state::Cov P = state::Cov::Zero();
  P.block<9, 9>(state::kVel, state::kVel) = kInertBlockVariance * Eigen::Matrix<double, 9, 9>::Identity();
  return P;
}

// T Exp(xi tau) as a deskew entry: body rates omega = phi, v_body = rho (T' = T xi^), so
// v_world = R rho and a_world = R (phi x rho) for PoseAt's constant-acceleration step.
ImuPoseSample SampleOnTwist(const Eigen::Isometry3d& T0, const lie::Vector6d& xi_per_s, TimeNs t0_ns,
                            TimeNs t_ns) {
  const double tau_s = static_cast<double>(t_ns - t0_ns) / kNsPerS;
  const Eigen::Isometry3d T = T0 * lie::ExpSE3(xi_per_s * tau_s);
  ImuPoseSample s;
  s.stamp_ns = t_ns;
  s.R_world_imu = T.linear();
  s.p_world_imu = T.translation();
  const Eigen::Vector3d rho = xi_per_s.head<3>(), phi = xi_per_s.tail<3>();
  s.v_world_imu = T.linear() * rho;
  s.acc_world_mps2 = T.linear() * phi.cross(rho);
  s.omega_imu_rad_s = phi;
  return s;
}

}  // namespace

ConstantVelocityModel::ConstantVelocityModel(const MotionModelParams& params) : params_(params) {}

NavState ConstantVelocityModel::Start(TimeNs stamp_ns, state::Cov& P) const {
  NavState x;
  x.stamp_ns = stamp_ns;
  x.gravity_world = Eigen::Vector3d(0.0, 0.0, -params_.gravity_mps2);
  P = InertBlocks();
  // The world frame is defined by this pose: tiny, not zero, so that P stays invertible in the IEKF.
  P.block<6, 6>(state::kRot, state::kRot) = 1e-12 * Eigen::Matrix<double, 6, 6>::Identity();
  return x;
}

MotionPrediction ConstantVelocityModel::Predict(const NavState& x, const state::Cov& P, TimeNs sweep_start_ns,
                                                TimeNs scan_end_ns) const {
  PGFF_CHECK(scan_end_ns >= x.stamp_ns, "prediction backwards in time: {} -> {} ns", x.stamp_ns, scan_end_ns);
  const double dt_s = static_cast<double>(scan_end_ns - x.stamp_ns) / kNsPerS;
  const lie::Vector6d xi_per_s = twist_per_s_.value_or(lie::Vector6d::Zero());
  const Eigen::Isometry3d T_x = x.T_world_imu();
  const Eigen::Isometry3d D = lie::ExpSE3(xi_per_s * dt_s);
  MotionPrediction out;
  out.state = x;
  out.state.stamp_ns = scan_end_ns;
  out.state.R_world_imu = (T_x * D).linear();
  out.state.p_world_imu = (T_x * D).translation();
  out.state.v_world_imu = out.state.R_world_imu * xi_per_s.head<3>();
  // Error-state Jacobian of T_x D for R = R^ Exp(dtheta), p = p^ + dp (state_layout.h):
  // dtheta' = R_D^T dtheta, dp' = dp - R_x [t_D]x dtheta.
  Eigen::Matrix<double, 6, 6> F = Eigen::Matrix<double, 6, 6>::Identity();
  F.block<3, 3>(state::kRot, state::kRot) = D.linear().transpose();
  F.block<3, 3>(state::kPos, state::kRot) = -T_x.linear() * lie::Hat(D.translation());
  Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Zero();
  const double sr = params_.sigma_rotation_rad_per_sqrt_s, sp = params_.sigma_position_m_per_sqrt_s;
  Q.block<3, 3>(state::kRot, state::kRot).diagonal().setConstant(sr * sr * dt_s);
  Q.block<3, 3>(state::kPos, state::kPos).diagonal().setConstant(sp * sp * dt_s);
  if (!twist_per_s_) {
    Q.block<3, 3>(state::kRot, state::kRot).diagonal().array() +=
        std::pow(params_.initial_sigma_rotation_rad, 2);
    Q.block<3, 3>(state::kPos, state::kPos).diagonal().array() +=
        std::pow(params_.initial_sigma_position_m, 2);
  }
  out.P = InertBlocks();
  out.P.topLeftCorner<6, 6>() = F * P.topLeftCorner<6, 6>() * F.transpose() + Q;
  const TimeNs first_ns = std::min(sweep_start_ns, x.stamp_ns);
  for (int k = 0; k <= kDeskewSteps; ++k) {
    const TimeNs t_ns = first_ns + (scan_end_ns - first_ns) * k / kDeskewSteps;
    out.poses.push_back(SampleOnTwist(T_x, xi_per_s, x.stamp_ns, t_ns));
  }
  return out;
}

void ConstantVelocityModel::Correct(const NavState& posterior) {
  if (last_ && posterior.stamp_ns > last_->stamp_ns) {
    const double dt_s = static_cast<double>(posterior.stamp_ns - last_->stamp_ns) / kNsPerS;
    twist_per_s_ = lie::LogSE3(last_->T_world_imu().inverse() * posterior.T_world_imu()) / dt_s;
  }
  last_ = posterior;
}

}  // namespace pgff

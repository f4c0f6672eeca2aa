#include "pgff/imu/propagation_step.h"

#include "pgff/lie/so3.h"

namespace pgff {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// Bias-corrected input and the mid-step attitude Gamma = Exp(phi / 2) (propagation_step.h).
struct StepTerms {
  Vector3d omega_imu_rad_s;  ///< w = w_m - bg
  Vector3d acc_imu_mps2;     ///< a = a_m - ba
  Matrix3d Gamma;            ///< Exp(w dt / 2)
};

StepTerms Terms(const NavState& x, const ImuInput& u, double dt_s) {
  StepTerms t;
  t.omega_imu_rad_s = u.gyro_rad_s - x.gyro_bias;
  t.acc_imu_mps2 = u.accel_mps2 - x.accel_bias;
  t.Gamma = lie::ExpSO3(0.5 * dt_s * t.omega_imu_rad_s);
  return t;
}

}  // namespace

Eigen::Vector3d StepWorldAcceleration(const NavState& x, const ImuInput& u, double dt_s) {
  const StepTerms t = Terms(x, u, dt_s);
  return x.R_world_imu * t.Gamma * t.acc_imu_mps2 + x.gravity_world;
}

NavState PredictMean(const NavState& x, const ImuInput& u, double dt_s) {
  const StepTerms t = Terms(x, u, dt_s);
  const Vector3d acc_world = x.R_world_imu * t.Gamma * t.acc_imu_mps2 + x.gravity_world;
  NavState out = x;
  out.R_world_imu = x.R_world_imu * lie::ExpSO3(dt_s * t.omega_imu_rad_s);
  out.p_world_imu = x.p_world_imu + x.v_world_imu * dt_s + 0.5 * acc_world * dt_s * dt_s;
  out.v_world_imu = x.v_world_imu + acc_world * dt_s;
  return out;
}

StepJacobians ComputeStepJacobians(const NavState& x, const ImuInput& u, double dt_s) {
  using namespace state;
  const StepTerms t = Terms(x, u, dt_s);
  const double dt = dt_s, dt2 = dt_s * dt_s;
  const Vector3d phi = dt * t.omega_imu_rad_s;
  const Matrix3d Jr = lie::RightJacobianSO3(phi);
  const Matrix3d B = x.R_world_imu * t.Gamma;
  const Matrix3d A = 0.5 * B * lie::Hat(t.acc_imu_mps2) * lie::RightJacobianSO3(0.5 * phi);
  const Matrix3d dacc_dtheta = -x.R_world_imu * lie::Hat(t.Gamma * t.acc_imu_mps2);
  const Matrix3d I = Matrix3d::Identity();

  StepJacobians J;
  Cov& F = J.F;
  F.setIdentity();
  F.block<3, 3>(kRot, kRot) = lie::ExpSO3(-phi);
  F.block<3, 3>(kRot, kBg) = -Jr * dt;
  F.block<3, 3>(kPos, kRot) = 0.5 * dt2 * dacc_dtheta;
  F.block<3, 3>(kPos, kVel) = I * dt;
  F.block<3, 3>(kPos, kBg) = 0.5 * dt2 * dt * A;
  F.block<3, 3>(kPos, kBa) = -0.5 * dt2 * B;
  F.block<3, 3>(kVel, kRot) = dt * dacc_dtheta;
  F.block<3, 3>(kVel, kBg) = dt2 * A;
  F.block<3, 3>(kVel, kBa) = -dt * B;

  auto& G = J.G;
  G.setZero();
  G.block<3, 3>(kRot, noise::kGyro) = -Jr;
  G.block<3, 3>(kPos, noise::kGyro) = 0.5 * dt2 * A;
  G.block<3, 3>(kVel, noise::kGyro) = dt * A;
  G.block<3, 3>(kPos, noise::kAccel) = -0.5 * dt * B;
  G.block<3, 3>(kVel, noise::kAccel) = -B;
  G.block<3, 3>(kBg, noise::kGyroBias) = I;
  G.block<3, 3>(kBa, noise::kAccelBias) = I;
  return J;
}

noise::Cov ContinuousNoiseCovariance(const ImuParams& params) {
  noise::Cov Qc = noise::Cov::Zero();
  auto set = [&Qc](int block, double density) {
    Qc.block<3, 3>(block, block) = density * density * Eigen::Matrix3d::Identity();
  };
  set(noise::kGyro, params.gyro_noise_density);
  set(noise::kAccel, params.accel_noise_density);
  set(noise::kGyroBias, params.gyro_bias_random_walk);
  set(noise::kAccelBias, params.accel_bias_random_walk);
  return Qc;
}

void PropagateStep(NavState& x, state::Cov& P, const ImuInput& u, double dt_s, const noise::Cov& Qc) {
  const StepJacobians J = ComputeStepJacobians(x, u, dt_s);
  P = J.F * P * J.F.transpose() + J.G * Qc * J.G.transpose() * dt_s;
  P = 0.5 * (P + P.transpose()).eval();
  x = PredictMean(x, u, dt_s);
}

}  // namespace pgff

#include "pgff/imu/initializer.h"

#include <cmath>

#include "pgff/common/error.h"
#include "pgff/lie/so3.h"

namespace pgff {
namespace {

struct WindowStats {
  Eigen::Vector3d mean_accel = Eigen::Vector3d::Zero(), var_accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gyro = Eigen::Vector3d::Zero(), var_gyro = Eigen::Vector3d::Zero();
};

/// Means and (unbiased) per-axis variances, two passes; accel multiplied by accel_scale.
WindowStats ComputeStats(const ImuSamples& samples, double accel_scale) {
  WindowStats s;
  const double n = static_cast<double>(samples.size());
  for (const ImuSample& x : samples) {
    s.mean_accel += accel_scale * x.accel_mps2 / n;
    s.mean_gyro += x.gyro_rad_s / n;
  }
  for (const ImuSample& x : samples) {
    s.var_accel += (accel_scale * x.accel_mps2 - s.mean_accel).cwiseAbs2() / (n - 1.0);
    s.var_gyro += (x.gyro_rad_s - s.mean_gyro).cwiseAbs2() / (n - 1.0);
  }
  return s;
}

/// R_world_imu with roll and pitch such that R^T e_z = up_imu, yaw 0.
Eigen::Matrix3d GravityAlignedRotation(const Eigen::Vector3d& up_imu) {
  const double roll = std::atan2(up_imu.y(), up_imu.z());
  const double pitch = std::atan2(-up_imu.x(), std::hypot(up_imu.y(), up_imu.z()));
  return lie::RotationFromRollPitchYaw(roll, pitch, 0.0);
}

/// Empty when the window looks static, else "moving during initialisation: ...".
std::string StaticCheck(const StaticInitReport& r, const ImuParams& params) {
  const double accel_std = r.accel_std_mps2.maxCoeff(), gyro_std = r.gyro_std_rad_s.maxCoeff();
  if (accel_std <= params.init_max_accel_std_mps2 && gyro_std <= params.init_max_gyro_std_rad_s) return {};
  return fmt::format(
      "moving during initialisation: accel std {:.3g} m/s^2 (max {:.3g}), gyro std {:.3g} rad/s (max {:.3g}) "
      "over {} samples",
      accel_std, params.init_max_accel_std_mps2, gyro_std, params.init_max_gyro_std_rad_s, r.samples_used);
}

/// The initial covariance of initializer.h.
state::Cov InitialCovariance(const Eigen::Matrix3d& R_world_imu, const WindowStats& s, double window_s,
                             std::size_t n, const ImuParams& p) {
  using namespace state;
  const double N = static_cast<double>(n);
  const double var_tilt = (p.init_accel_bias_std_mps2 * p.init_accel_bias_std_mps2 + s.var_accel.mean() / N) /
                          (p.gravity_mps2 * p.gravity_mps2);
  const Eigen::Vector3d var_rot_world(var_tilt, var_tilt, p.init_yaw_std_rad * p.init_yaw_std_rad);
  Cov P = Cov::Zero();
  // R Exp(d_body) = Exp(R d_body) R: the world-frame covariance maps to R^T Sigma R in the body frame.
  const Eigen::Matrix3d P_rot = R_world_imu.transpose() * var_rot_world.asDiagonal() * R_world_imu;
  P.block<3, 3>(kRot, kRot) = 0.5 * (P_rot + P_rot.transpose());
  P.block<3, 3>(kPos, kPos).diagonal().setConstant(p.init_position_std_m * p.init_position_std_m);
  P.block<3, 3>(kVel, kVel).diagonal().setConstant(p.init_velocity_std_mps * p.init_velocity_std_mps);
  P.block<3, 3>(kBg, kBg).diagonal() =
      s.var_gyro / N +
      Eigen::Vector3d::Constant(p.gyro_bias_random_walk * p.gyro_bias_random_walk * window_s);
  P.block<3, 3>(kBa, kBa).diagonal().setConstant(p.init_accel_bias_std_mps2 * p.init_accel_bias_std_mps2);
  return P;
}

}  // namespace

void StaticInitializer::Add(const ImuSample& sample) {
  if (!samples_.empty() && sample.stamp_ns < samples_.back().stamp_ns) {
    throw InputError(fmt::format("IMU sample at {} ns is older than the previous one at {} ns",
                                 sample.stamp_ns, samples_.back().stamp_ns));
  }
  if (!samples_.empty() && sample.stamp_ns == samples_.back().stamp_ns) return;
  samples_.push_back(sample);
}

bool StaticInitializer::WindowComplete() const {
  return samples_.size() >= kMinSamples &&
         NsToSeconds(samples_.back().stamp_ns - samples_.front().stamp_ns) >= params_.init_duration_s;
}

StaticInitResult StaticInitializer::Initialize() const {
  PGFF_CHECK(WindowComplete(), "initialisation window incomplete ({} samples)", samples_.size());
  const WindowStats s = ComputeStats(samples_, params_.accel_scale);
  StaticInitResult result;
  StaticInitReport& r = result.report;
  r.samples_used = samples_.size();
  r.window_s = NsToSeconds(samples_.back().stamp_ns - samples_.front().stamp_ns);
  r.mean_accel_norm_mps2 = s.mean_accel.norm();
  r.accel_std_mps2 = s.var_accel.cwiseSqrt();
  r.gyro_std_rad_s = s.var_gyro.cwiseSqrt();
  r.gyro_noise_density_seen =
      r.gyro_std_rad_s * std::sqrt(r.window_s / static_cast<double>(r.samples_used - 1));
  r.accel_scale = params_.accel_scale;
  if (params_.accel_scale_from_gravity && r.mean_accel_norm_mps2 > 0.0) {
    r.accel_scale *= params_.gravity_mps2 / r.mean_accel_norm_mps2;  // FAST-LIO2: 9.81 / |mean_acc|
  }
  r.failure = StaticCheck(r, params_);
  if (r.failure.empty() && std::abs(r.mean_accel_norm_mps2 * r.accel_scale / params_.accel_scale -
                                    params_.gravity_mps2) > 0.5 * params_.gravity_mps2) {
    r.failure =
        fmt::format("accelerometer reads |a| = {:.4g} m/s^2 at rest, not gravity (units? accel_scale)",
                    r.mean_accel_norm_mps2);
  }
  NavState& x = result.state;
  x.stamp_ns = samples_.back().stamp_ns;
  x.R_world_imu = GravityAlignedRotation(s.mean_accel.normalized());
  x.gyro_bias = s.mean_gyro;
  x.gravity_world = Eigen::Vector3d(0.0, 0.0, -params_.gravity_mps2);
  result.P = InitialCovariance(x.R_world_imu, s, r.window_s, r.samples_used, params_);
  result.ok = r.failure.empty();
  return result;
}

ImuParams WithInitialisedAccelScale(ImuParams params, const StaticInitReport& report) {
  params.accel_scale = report.accel_scale;
  return params;
}

}  // namespace pgff

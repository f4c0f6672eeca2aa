// Shared pieces of the imu tests: analytic trajectories, IMU sampling from them, truth as a NavState.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "pgff/common/nav_state.h"
#include "pgff/common/rng.h"
#include "pgff/imu/state_layout.h"
#include "pgff/lie/so3.h"
#include "pgff/sim/continuous_trajectory.h"
#include "pgff/sim/imu_synth.h"

namespace pgff::test {

/// Stamp of trajectory time 0 in every imu test.
inline constexpr TimeNs kEpochNs = 1'600'000'000'000'000'000;

inline TimeNs StampAt(double t_s) {
  return kEpochNs + SecondsToNs(t_s);
}
inline double TimeOf(TimeNs stamp_ns) {
  return NsToSeconds(stamp_ns - kEpochNs);
}

/// R(t) = R0 Exp(omega_body t), p(t) = p0 + v0 t + 1/2 a t^2: constant body rate, constant world
/// acceleration (so the specific force is constant in the body only when omega_body = 0).
class ConstantTwistTrajectory final : public sim::ContinuousTrajectory {
 public:
  struct Motion {
    Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
    Eigen::Vector3d omega_body_rad_s = Eigen::Vector3d::Zero();
    Eigen::Vector3d p0_world_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d v0_world_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d a_world_mps2 = Eigen::Vector3d::Zero();
  };
  ConstantTwistTrajectory(const Motion& m, double t0_s, double t1_s) : m_(m), t0_(t0_s), t1_(t1_s) {}
  double StartTime() const override { return t0_; }
  double EndTime() const override { return t1_; }
  sim::BodyKinematics Evaluate(double t_s) const override {
    const double t = std::clamp(t_s, t0_, t1_);
    sim::BodyKinematics k;
    k.R_world_body = m_.R0 * lie::ExpSO3(t * m_.omega_body_rad_s);
    k.p_world_body = m_.p0_world_m + t * m_.v0_world_mps + 0.5 * t * t * m_.a_world_mps2;
    k.v_world_body = m_.v0_world_mps + t * m_.a_world_mps2;
    k.a_world_body = m_.a_world_mps2;
    k.omega_body = m_.omega_body_rad_s;
    return k;
  }

 private:
  Motion m_;
  double t0_, t1_;
};

/// At rest with attitude R0 plus a sinusoidal shake of the position (amplitude, Hz) along world x.
class ShakingTrajectory final : public sim::ContinuousTrajectory {
 public:
  ShakingTrajectory(const Eigen::Matrix3d& R0, double amplitude_m, double frequency_hz)
      : R0_(R0), amplitude_m_(amplitude_m), w_(2.0 * std::numbers::pi * frequency_hz) {}
  double StartTime() const override { return -10.0; }
  double EndTime() const override { return 10.0; }
  sim::BodyKinematics Evaluate(double t) const override {
    sim::BodyKinematics k;
    k.R_world_body = R0_;
    k.p_world_body.x() = amplitude_m_ * std::sin(w_ * t);
    k.v_world_body.x() = amplitude_m_ * w_ * std::cos(w_ * t);
    k.a_world_body.x() = -amplitude_m_ * w_ * w_ * std::sin(w_ * t);
    return k;
  }

 private:
  Eigen::Matrix3d R0_;
  double amplitude_m_, w_;
};

/// The simulator's noise-free IMU on [t0, t1] (stamps kEpochNs + t).
inline ImuSamples NoiseFreeImu(const sim::ContinuousTrajectory& trajectory, double rate_hz, double t0_s,
                               double t1_s) {
  Rng rng(1);
  return sim::SynthesizeImu(trajectory, sim::NoiseFree(sim::ImuPresetByName("bmi088")), rate_hz, t0_s, t1_s,
                            kEpochNs, rng)
      .samples;
}

/// The true state at trajectory time t (biases given).
inline NavState TruthAt(const sim::ContinuousTrajectory& trajectory, double t_s,
                        const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero(),
                        const Eigen::Vector3d& accel_bias = Eigen::Vector3d::Zero()) {
  const sim::BodyKinematics k = trajectory.Evaluate(t_s);
  NavState x;
  x.stamp_ns = StampAt(t_s);
  x.R_world_imu = k.R_world_body;
  x.p_world_imu = k.p_world_body;
  x.v_world_imu = k.v_world_body;
  x.gyro_bias = gyro_bias;
  x.accel_bias = accel_bias;
  return x;
}

inline double RotationErrorRad(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return lie::LogSO3(R_b.transpose() * R_a).norm();
}

}  // namespace pgff::test

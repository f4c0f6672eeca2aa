// IMU noise model and initialisation (continuous-time densities as in IMU datasheets / Kalibr).
#pragma once

#include "pgff/common/params.h"

namespace pgff {

struct ImuParams {
  double gyro_noise_density = 1.7e-4;      ///< rad/s/sqrt(Hz) (white noise on the gyroscope)
  double accel_noise_density = 2.0e-3;     ///< m/s^2/sqrt(Hz) (white noise on the accelerometer)
  double gyro_bias_random_walk = 2.0e-5;   ///< rad/s^2/sqrt(Hz)
  double accel_bias_random_walk = 3.0e-4;  ///< m/s^3/sqrt(Hz)
  double gravity_mps2 = 9.81;              ///< magnitude of gravity
  double init_duration_s = 0.5;            ///< static initialisation window (gravity, gyro bias)
  double max_gap_s = 0.05;                 ///< gaps longer than this are reported and counted
  double accel_scale = 1.0;                ///< multiplies accelerometer samples (9.80665 for IMUs in g)
  /// FAST-LIO2's habit: also scale the accelerometer by gravity_mps2 / |mean accel| of the static window.
  bool accel_scale_from_gravity = false;
  double init_max_accel_std_mps2 = 0.3;    ///< per-axis accel std above this: moving during init
  double init_max_gyro_std_rad_s = 0.03;   ///< per-axis gyro std above this: moving during init
  double init_accel_bias_std_mps2 = 0.05;  ///< prior std of b_a (unobservable at rest; sets the tilt std)
  double init_yaw_std_rad = 1e-3;          ///< yaw is the world's gauge (yaw 0 at init); small, not 0
  double init_position_std_m = 1e-3;       ///< position is the world's gauge (origin at init)
  double init_velocity_std_mps = 0.01;     ///< the platform is checked to be static

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("gyro_noise_density", gyro_noise_density, "rad/s/sqrt(Hz)", "gyroscope white noise");
    v("accel_noise_density", accel_noise_density, "m/s^2/sqrt(Hz)", "accelerometer white noise");
    v("gyro_bias_random_walk", gyro_bias_random_walk, "rad/s^2/sqrt(Hz)", "gyroscope bias random walk");
    v("accel_bias_random_walk", accel_bias_random_walk, "m/s^3/sqrt(Hz)", "accelerometer bias random walk");
    v("gravity_mps2", gravity_mps2, "m/s^2", "gravity magnitude");
    v("init_duration_s", init_duration_s, "s", "static initialisation window");
    v("max_gap_s", max_gap_s, "s", "IMU gaps longer than this are warned about and counted");
    v("accel_scale", accel_scale, "", "accelerometer scale (9.80665 if the IMU reports g)");
    v("accel_scale_from_gravity", accel_scale_from_gravity, "",
      "also scale accel by gravity / |mean accel| of the static window (FAST-LIO2)");
    v("init_max_accel_std_mps2", init_max_accel_std_mps2, "m/s^2",
      "largest per-axis accel std of a static initialisation window");
    v("init_max_gyro_std_rad_s", init_max_gyro_std_rad_s, "rad/s",
      "largest per-axis gyro std of a static initialisation window");
    v("init_accel_bias_std_mps2", init_accel_bias_std_mps2, "m/s^2", "initial std of the accel bias");
    v("init_yaw_std_rad", init_yaw_std_rad, "rad", "initial yaw std (gauge)");
    v("init_position_std_m", init_position_std_m, "m", "initial position std (gauge)");
    v("init_velocity_std_mps", init_velocity_std_mps, "m/s", "initial velocity std");
  }
};

}  // namespace pgff

// IMU noise model and initialisation (continuous-time densities as in IMU datasheets / Kalibr).
#pragma once

#include "pgff/common/params.h"

namespace pgff {

struct ImuParams {
  double gyro_noise_density = 1.7e-4;         ///< rad/s/sqrt(Hz) (white noise on the gyroscope)
  double accel_noise_density = 2.0e-3;        ///< m/s^2/sqrt(Hz) (white noise on the accelerometer)
  double gyro_bias_random_walk = 2.0e-5;      ///< rad/s^2/sqrt(Hz)
  double accel_bias_random_walk = 3.0e-4;     ///< m/s^3/sqrt(Hz)
  double gravity_mps2 = 9.81;                 ///< magnitude of gravity
  double init_duration_s = 0.5;               ///< static initialisation window (gravity, gyro bias)
  double max_gap_s = 0.05;                    ///< gaps longer than this are reported and counted
  double accel_scale = 1.0;                   ///< multiplies accelerometer samples (9.80665 for IMUs in g)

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
  }
};

}  // namespace pgff

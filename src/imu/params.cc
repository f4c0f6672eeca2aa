#include "pgff/imu/params.h"

namespace pgff {

ValidationErrors ImuParams::Validate() const {
  ValidationErrors e;
  RequirePositive(e, gyro_noise_density, "gyro_noise_density");
  RequirePositive(e, accel_noise_density, "accel_noise_density");
  RequirePositive(e, gyro_bias_random_walk, "gyro_bias_random_walk");
  RequirePositive(e, accel_bias_random_walk, "accel_bias_random_walk");
  RequireInRange(e, gravity_mps2, 9.7, 9.9, "gravity_mps2");
  RequireInRange(e, init_duration_s, 0.0, 30.0, "init_duration_s");
  RequirePositive(e, max_gap_s, "max_gap_s");
  RequirePositive(e, accel_scale, "accel_scale");
  RequirePositive(e, init_max_accel_std_mps2, "init_max_accel_std_mps2");
  RequirePositive(e, init_max_gyro_std_rad_s, "init_max_gyro_std_rad_s");
  RequirePositive(e, init_accel_bias_std_mps2, "init_accel_bias_std_mps2");
  RequirePositive(e, init_yaw_std_rad, "init_yaw_std_rad");
  RequirePositive(e, init_position_std_m, "init_position_std_m");
  RequirePositive(e, init_velocity_std_mps, "init_velocity_std_mps");
  return e;
}

}  // namespace pgff

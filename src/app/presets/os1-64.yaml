# Ouster OS1-64 with its built-in IMU (ICM-20948).
sensor:
  lidar_model: os1-64
  num_rings: 64
  scan_rate_hz: 10.0
  blind_m: 0.8
  max_range_m: 120.0
  imu_rate_hz: 100.0
  # Ouster metadata: lidar_to_sensor = Rz(180 deg), t = (0, 0, 36.18 mm); imu_to_sensor t = (6.253, -11.775,
  # 7.645) mm, no rotation. Read your sensor's metadata JSON for the exact values.
  t_imu_lidar_m: [-0.006253, 0.011775, 0.028535]
  rpy_imu_lidar_deg: [0.0, 0.0, 180.0]
imu:
  # ICM-20948 datasheet: gyro 0.015 deg/s/sqrt(Hz), accel 230 ug/sqrt(Hz); bias walks typical for MEMS.
  gyro_noise_density: 2.62e-4
  accel_noise_density: 2.26e-3
  gyro_bias_random_walk: 1.0e-4
  accel_bias_random_walk: 3.0e-3

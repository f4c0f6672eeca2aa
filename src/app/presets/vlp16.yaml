# Velodyne VLP-16 (Puck) with a MEMS IMU (BMI088 class). Set the extrinsic of your own rig.
sensor:
  lidar_model: vlp16
  num_rings: 16
  scan_rate_hz: 10.0
  blind_m: 0.5
  max_range_m: 100.0
  imu_rate_hz: 200.0
  t_imu_lidar_m: [0.0, 0.0, 0.0]
  rpy_imu_lidar_deg: [0.0, 0.0, 0.0]
imu:
  # BMI088 datasheet: gyro 0.014 deg/s/sqrt(Hz), accel 175 ug/sqrt(Hz); bias walks typical for MEMS.
  gyro_noise_density: 2.44e-4
  accel_noise_density: 1.72e-3
  gyro_bias_random_walk: 1.0e-4
  accel_bias_random_walk: 3.0e-3

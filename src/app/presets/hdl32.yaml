# Velodyne HDL-32E on a Segway with a Microstrain 3DM-GX3 IMU, as in NCLT.
# Keys override the built-in defaults; `pgff config dump --preset hdl32` shows everything.
sensor:
  lidar_model: hdl32
  num_rings: 32
  scan_rate_hz: 10.0
  blind_m: 1.0
  max_range_m: 100.0
  imu_rate_hz: 100.0
  # T_imu_lidar from the NCLT paper's x_body_velodyne = [0.002, -0.004, -0.957, 0.807, 0.166, -90.703] and
  # x_body_ms25 = [-0.11, -0.18, -0.71, 0, 0, 0] (metres, degrees; the IMU is not rotated in the body).
  t_imu_lidar_m: [0.112, 0.176, -0.247]
  rpy_imu_lidar_deg: [0.807, 0.166, -90.703]
imu:
  # 3DM-GX3-25 datasheet: gyro 0.03 deg/s/sqrt(Hz), accel 80 ug/sqrt(Hz). The bias random walks are not on
  # the datasheet; these are typical values for this class of IMU.
  gyro_noise_density: 5.24e-4
  accel_noise_density: 7.85e-4
  gyro_bias_random_walk: 4.0e-5
  accel_bias_random_walk: 1.0e-3

# Velodyne HDL-64E on a car with an OXTS RT3003 GPS/INS, as in KITTI.
sensor:
  lidar_model: hdl64
  num_rings: 64
  scan_rate_hz: 10.0
  blind_m: 2.5
  max_range_m: 120.0
  imu_rate_hz: 100.0
  # Inverse of KITTI raw calib_imu_to_velo.txt (2011_09_26): the LiDAR origin in the IMU frame.
  t_imu_lidar_m: [0.8105, -0.3071, 0.8027]
  rpy_imu_lidar_deg: [-0.8493, 0.1166, 0.0433]
imu:
  # RT3003 angular random walk 0.2 deg/sqrt(h) = 5.8e-5 rad/s/sqrt(Hz). The accelerometer and bias values are
  # INS-grade orders of magnitude, not datasheet values.
  gyro_noise_density: 5.8e-5
  accel_noise_density: 1.0e-3
  gyro_bias_random_walk: 1.0e-6
  accel_bias_random_walk: 1.0e-4

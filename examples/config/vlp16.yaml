# examples/config/vlp16.yaml: every parameter of a pgff run for a Velodyne VLP-16 (Puck) with a BMI088-class
# MEMS IMU (set the extrinsic of your own rig): the built-in defaults with the vlp16 preset applied, each
# with its unit and meaning.
#
# Use it as the start of your own configuration: copy it, change what differs on your rig (the extrinsic
# sensor.t_imu_lidar_m / rpy_imu_lidar_deg, the IMU noise densities, blind_m, ...), delete the keys you
# keep (a config file overrides any subset of the defaults), then
#   pgff run INPUT --config my_rig.yaml --out DIR
# `pgff config dump --config my_rig.yaml` prints what a run will use. Command-line flags (--method,
# --loop, --seed, ...) still override the file.
#
# Everything below this block is exactly `pgff config dump --preset vlp16` (the preset's source is
# src/app/presets/vlp16.yaml); the test cli.example_config_vlp16 fails when the two drift apart.
#
# pgff 0.1.0 resolved configuration. Units and meaning after each key.

run:
  method: "pgff"  # pgff|uniform|gnc|pgff-gnc
  mode: "auto"  # auto|lidar-inertial|lidar-only (auto: lidar-inertial when there is an IMU)
  seed: 1  # random seed
  threads: 0  # worker threads, 0 = all cores (outputs do not depend on it)

sensor:
  lidar_model: "vlp16"  # LiDAR model: hdl32|hdl64|vlp16|os1-64|generic
  num_rings: 16  # number of laser rings [beams]
  scan_rate_hz: 10.0  # sweep rate [Hz]
  blind_m: 0.5  # minimum range kept [m]
  max_range_m: 100.0  # maximum range kept [m]
  imu_rate_hz: 200.0  # nominal IMU rate [Hz]
  t_imu_lidar_m: [0.0, 0.0, 0.0]  # translation of T_imu_lidar (LiDAR origin in the IMU frame) [m]
  rpy_imu_lidar_deg: [0.0, 0.0, 0.0]  # rotation of T_imu_lidar as roll, pitch, yaw (ZYX) [deg]

imu:
  gyro_noise_density: 0.000244  # gyroscope white noise [rad/s/sqrt(Hz)]
  accel_noise_density: 0.00172  # accelerometer white noise [m/s^2/sqrt(Hz)]
  gyro_bias_random_walk: 0.0001  # gyroscope bias random walk [rad/s^2/sqrt(Hz)]
  accel_bias_random_walk: 0.003  # accelerometer bias random walk [m/s^3/sqrt(Hz)]
  gravity_mps2: 9.81  # gravity magnitude [m/s^2]
  init_duration_s: 0.5  # static initialisation window [s]
  max_gap_s: 0.05  # IMU gaps longer than this are warned about and counted [s]
  accel_scale: 1.0  # accelerometer scale (9.80665 if the IMU reports g)
  accel_scale_from_gravity: false  # also scale accel by gravity / |mean accel| of the static window (FAST-LIO2)
  init_max_accel_std_mps2: 0.3  # largest per-axis accel std of a static initialisation window [m/s^2]
  init_max_gyro_std_rad_s: 0.03  # largest per-axis gyro std of a static initialisation window [rad/s]
  init_accel_bias_std_mps2: 0.05  # initial std of the accel bias [m/s^2]
  init_yaw_std_rad: 0.001  # initial yaw std (gauge) [rad]
  init_position_std_m: 0.001  # initial position std (gauge) [m]
  init_velocity_std_mps: 0.01  # initial velocity std [m/s]

preprocess:
  voxel_size_m: 0.5  # voxel size of the registration downsampling [m]
  point_stride: 1  # keep every n-th raw point
  deskew: "auto"  # auto|imu|none
  missing_time: "azimuth"  # azimuth|none: what to do for scans without per-point time
  elevation_correction_deg: 0.0  # added to every point's elevation (KITTI's HDL-64E: 0.205) [deg]

local_map:
  voxel_size_m: 0.5  # map voxel size [m]
  max_points_per_voxel: 20  # points kept per voxel [points]
  min_point_spacing_m: 0.1  # a new point this close to one in its voxel is dropped [m]
  extent_m: 100.0  # local map radius around the sensor [m]
  knn: 10  # neighbours for the point-to-plane fit [points]
  max_neighbour_distance_m: 2.24  # farthest neighbour accepted [m]
  min_plane_spread_ratio: 0.1  # reject line-like plane neighbourhoods: middle/largest scatter eigenvalue below this (0: off)

iekf:
  max_iterations: 4  # maximum IEKF iterations per frame
  convergence_eps: 0.001  # state-change convergence threshold
  plane_threshold_m: 0.1  # plane validity threshold [m]
  point_noise_std_m: 0.0316  # point-to-plane measurement noise (Omega_i = 1/sigma^2) [m]
  max_residual_range_factor: 9.0  # residual gate |r| < sqrt(range)/factor

gnc:
  loss: "tls"  # tls|geman-mcclure
  noise_bound_m: 0.15  # inlier residual bound c-bar [m]
  noise_bound_per_range: 0.003  # growth of the inlier bound with range: c_k = sqrt(c^2 + (this * range)^2) [m/m]
  mu_step: 1.4  # GNC continuation factor
  max_steps: 10  # maximum GNC steps
  guard_min_retained: 0.5  # directions keeping less of their information under GNC weights fall back to unweighted (0 = off)

motion_model:
  sigma_position_m_per_sqrt_s: 0.1  # LiDAR-only: position random walk of the constant-velocity prediction [m/sqrt(s)]
  sigma_rotation_rad_per_sqrt_s: 0.05  # LiDAR-only: rotation random walk of the constant-velocity prediction [rad/sqrt(s)]
  initial_sigma_position_m: 1.0  # LiDAR-only: first-motion position std [m]
  initial_sigma_rotation_rad: 0.1  # LiDAR-only: first-motion rotation std [rad]
  gravity_mps2: 9.81  # LiDAR-only: nominal gravity (not estimated) [m/s^2]

surprise:
  k: 20  # k-NN size of the local covariance (eq 3) [points]
  voxel_size_m: 0.5  # delta_v: voxel size of the descriptor statistics (eq 8) [m]
  region_radius_voxels: 3  # r_v: regional radius (eq 9) [voxels]
  alpha_s: 2.0  # alpha_S: surprise influence, w_S = 1 + alpha_S S (eq 10)
  sigma_r_voxels: 1.5  # sigma_r: Gaussian smoothing of eq 9 [voxels]
  epsilon: 1e-06  # stability constant of eqs 4-7
  neighbour_radius_m: 2.0  # k-NN search radius of the covariance [m]
  neighbourhood: "map"  # map (3x3x3 map voxels, cached: fastest) | knn (eq 3 literally) | cells (3x3x3 scan cells)
  cell_size_m: 0.5  # cells neighbourhood: cell edge [m]
  map_refresh_ratio: 0.25  # map neighbourhood: recompute a block's cache when its map surroundings grew by this share (0: exact)

consensus:
  num_particles: 50  # M: base particle count
  tau_c_m: 0.3  # tau_c: correspondence threshold (eq 12) [m]
  beta: 2.0  # beta: consensus sharpness (eq 15)
  gamma: 0.5  # gamma: resampling threshold on N_eff / M (eq 16)
  sigma_d_m: 0.1  # sigma_d: particle likelihood scale (eq 14) [m]
  s_min: 0.05  # S_min: lazy evaluation threshold on the surprise
  eta: 0.1  # eta: jitter scale of the resampled particles (eq 17)
  m_min: 50  # M_min of the adaptive particle count
  m_max: 100  # M_max of the adaptive particle count
  kappa: 1000.0  # kappa of the adaptive particle count [1/(m^2 or rad^2)]
  adaptive_count: true  # scale M with tr(Sigma) (false: fixed M)
  lazy_fraction: 0.3  # share of points (highest surprise) the particles evaluate
  skipped_consensus: "mean"  # mean|one: consensus of points lazy evaluation skips
  min_frame_consensus: 0.05  # below this mean consensus a frame falls back to C = 1 (surprise-only weights)
  ablation: "none"  # none|no-surprise|no-particles|no-coupling (paper Table 7)
  fixed_jitter_rot_rad: 0.005  # jitter std of the no-coupling ablation (rotation) [rad]
  fixed_jitter_pos_m: 0.02  # jitter std of the no-coupling ablation (position) [m]
  reuse_prior_planes: true  # particles reuse the planes met at the prior pose (same distances; false: a search per particle)
  correspondence_at_prior: true  # every particle measures the plane met at the prior pose (one correspondence per point: faster)
  settle_votes: true  # correspondence_at_prior: points no particle can move across tau_c vote once (false: per particle)

degeneracy:
  mode: "project"  # off (the paper) | project: drop update information the scan geometry lacks
  weak_ratio: 0.02  # rho: directions below rho x the strongest of their block are weak
  min_planarity: 0.5  # a_2D a point needs for its normal to count as geometry

scan_context:
  num_rings: 20  # Scan Context radial bins
  num_sectors: 60  # Scan Context azimuthal bins
  max_radius_m: 80.0  # Scan Context maximum radius [m]
  num_candidates: 10  # ring-key candidates per query
  exclude_recent_keyframes: 50  # recent keyframes excluded [keyframes]
  tau_init: 0.7  # tau_init: similarity needed to create a hypothesis
  height_offset_m: 2.0  # added to point heights so ground bins are positive [m]

loop_verification:
  method: "gicp"  # gicp|icp
  max_correspondence_m: 0.6  # registration correspondence distance [m]
  min_fitness: 0.5  # minimum registration fitness
  max_rmse_m: 0.35  # maximum inlier RMSE [m]
  submap_radius_keyframes: 5  # submap half-width around the match [keyframes]
  coarse_correspondence_m: 3.0  # correspondence distance of the coarse stage [m]
  max_iterations: 30  # registration iterations per stage
  voxel_size_m: 0.5  # voxel size of query and submap before registration [m]
  normal_radius_m: 1.0  # radius of normal and covariance estimation [m]
  max_verifications: 3  # candidates registered per keyframe
  information_scale: 0.016  # loop edge information = this x GICP's residual-calibrated Hessian (independent share of points)
  rotation_information_scale: 0.027  # further factor on the loop edge information's rotation block
  odometry_gate_fraction: 0.05  # loop correction allowed per metre travelled between the keyframes (0: no odometry gate)
  odometry_gate_min_m: 3.0  # smallest loop correction always allowed [m]
  odometry_gate_place_radius_m: 10.0  # scans of one place are at most this far apart (odometry pre-gate) [m]
  odometry_gate_min_deg: 5.0  # smallest loop rotation correction always allowed [deg]
  odometry_gate_deg_per_100m: 5.0  # loop rotation correction allowed per 100 m travelled between the keyframes [deg]

hypotheses:
  mode: "deferred"  # deferred|immediate|off
  tau_commit: 50.0  # tau_commit: commitment posterior ratio (eq 23)
  tau_reject: 0.01  # tau_reject: rejection posterior (eq 24)
  h_max: 20  # H_max: maximum active hypotheses
  t_max_frames: 100  # T_max: hypothesis age limit [frames]
  prior_scale: 0.5  # prior of a new hypothesis = prior_scale * similarity * fitness
  prior_min: 0.05  # smallest prior of a new hypothesis
  prior_odometry_drift_fraction: 0.03  # odometry prior sigma per metre between the keyframes (deferred only; 0: no odometry prior)
  prior_odometry_min_m: 3.0  # smallest sigma of the odometry prior [m]
  duplicate_distance_m: 2.0  # placement distance of a duplicate hypothesis [m]
  duplicate_angle_deg: 10.0  # placement angle of a duplicate hypothesis [deg]
  skip_verification_distance_m: 5.0  # no registration when an active hypothesis places the query this near the match [m]
  evidence_model: "mixture"  # paper|mixture: per-point likelihood of eq 21
  evidence_points: 500  # scan points used for evidence per frame
  evidence_sigma_m: 0.06  # sigma_r of the inlier residual Gaussian (eq 21) [m]
  evidence_outlier_range_m: 1.5  # uniform outlier range and coverage radius [m]
  evidence_plane_max_distance_m: 0.5  # point-to-plane residual when the nearest map point is this close [m]
  evidence_inlier_fraction: 0.87  # inlier share under a true hypothesis
  evidence_chance_fraction: 0.7  # chance inlier share under the null h_0
  evidence_weight: 20.0  # effective independent observations per frame
  evidence_footprint_m: 12.0  # empty old map this near an old keyframe is an outlier [m]
  evidence_region_radius_m: 30.0  # evidence only this near the match keyframe [m]
  evidence_min_covered_points: 30  # points near the old map needed

keyframes:
  distance_m: 1.0  # keyframe translation threshold [m]
  angle_deg: 10.0  # keyframe rotation threshold [deg]
  scan_voxel_size_m: 0.2  # voxel size of stored keyframe scans [m]
  store_memory_mb: 256.0  # memory of stored keyframe scans before they spill to a temporary file (0: no limit) [MB]

pose_graph:
  loop_loss: "cauchy"  # cauchy|huber|none: robust loss of loop edges
  loop_loss_scale: 5.0  # robust loss scale
  max_iterations: 100  # Ceres iterations per optimisation
  loss_continuation_steps: 4  # GNC stages of the loop loss (1: none)
  loss_continuation_factor: 10.0  # loop loss scale ratio between GNC stages
  num_threads: 1  # Ceres threads (1: deterministic)
  odometry_edges: "filter"  # filter|drift: source of the odometry edge covariance
  odometry_min_sigma_m: 0.001  # floor of the odometry edge translation sigma [m]
  odometry_min_sigma_deg: 0.01  # floor of the odometry edge rotation sigma [deg]
  loop_tilt_information_scale: 1.0  # factor on loop edges' roll/pitch information (1: 6-DoF loops, as the paper; 1e-4: 4-DoF)

global_map:
  voxel_size_m: 0.1  # global map voxel size [m]
  max_points: 20000000  # bound on the global map size [points]
  write_attributes: true  # write per-point PGFF attributes to map.ply

drift_model:
  rot_sigma_deg_per_sqrt_m: 0.021  # odometry drift model (NEES in the world frame): attitude random walk per distance travelled [deg/sqrt(m)]
  pos_sigma_m_per_sqrt_m: 0.0052  # odometry drift model: position random walk per distance travelled [m/sqrt(m)]

place_recognition:
  descriptor: "scan-context"  # scan-context|std: place-recognition front end of loop closure

std_descriptor:
  exclude_recent_keyframes: 50  # recent keyframes excluded [keyframes]
  accumulate_keyframes: 3  # keyframes accumulated per descriptor [keyframes]
  voxel_size_m: 1.0  # plane voxel size [m]
  min_voxel_points: 10  # points needed to fit a voxel's plane
  plane_max_eigenvalue_m2: 0.01  # smallest covariance eigenvalue of a plane [m^2]
  merge_normal_difference: 0.2  # normal difference of merged plane voxels
  merge_distance_m: 0.3  # plane distance of merged plane voxels [m]
  image_resolution_m: 0.5  # pixel size of the projection image [m]
  projection_min_m: 0.5  # smallest projected distance from a plane [m]
  projection_max_m: 5.0  # largest projected distance from a plane [m]
  min_pixel_points: 2  # projected points needed in a peak pixel
  nms_window_pixels: 2  # half width of the image NMS window [pixels]
  peak_margin_m: 0.2  # a peak exceeds the rest of its window by this [m]
  corner_max_normal_dot: 0.5  # largest |dot| of two normals meeting at a corner
  corner_min_plane_points: 30  # points of a plane that forms corners
  corner_reach_voxels: 2  # distance of a corner's planes from it [voxels]
  nms_radius_m: 2.0  # 3D non-maximum suppression radius of keypoints [m]
  max_keypoints: 100  # strongest keypoints kept per keyframe
  neighbours_k: 10  # nearest keypoints forming triangles with each keypoint
  min_side_m: 2.0  # shortest triangle side used [m]
  max_side_m: 50.0  # longest triangle side used [m]
  side_resolution_m: 0.2  # side-length quantisation of the hash key [m]
  max_normal_dot_difference: 0.3  # normal dot difference of matched triangles
  vote_candidates: 50  # keyframes with most votes checked geometrically
  vertex_tolerance_m: 0.5  # vertex distance of agreeing triangle matches [m]
  max_hypothesis_matches: 200  # triangle matches tried as transforms
  min_agreeing_matches: 3  # agreeing triangle matches needed
  normal_tolerance: 0.1  # 1 - |dot| allowed between matched plane normals
  plane_distance_m: 0.3  # point-to-plane distance of matched plane voxels [m]
  refine_iterations: 8  # plane-to-plane refinement iterations
  min_plane_overlap: 0.4  # plane overlap needed to pass a candidate on
  num_candidates: 10  # candidates passed on per keyframe

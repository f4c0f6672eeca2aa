add_library(pgff_test_support STATIC support/shared_data.cc support/temp_dirs.cc)
target_include_directories(pgff_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(pgff_test_support PUBLIC GTest::gtest)

pgff_add_test(NAME test_common
  SOURCES common/csv_test.cc common/text_table_test.cc common/time_test.cc common/rng_test.cc common/scan_test.cc
  DEPS pgff::common)

# Module test executables are added below, one per module (tests/<module>/).

pgff_add_test(NAME test_app
  SOURCES app/config_test.cc app/config_enums_test.cc app/progress_test.cc
  DEPS pgff::app)

pgff_add_test(NAME test_lie SOURCES lie/so3_test.cc lie/se3_test.cc DEPS pgff::lie)

if(TARGET pgff)
  add_subdirectory(cli)
endif()

pgff_add_test(NAME test_eval
  SOURCES eval/align_test.cc eval/association_test.cc eval/golden_evo_test.cc eval/golden_kitti_test.cc
          eval/kitti_test.cc eval/metrics_test.cc eval/trajectory_io_test.cc eval/nees_test.cc
          eval/drift_covariance_test.cc
  DEPS pgff::eval pgff::lie)

# --- results: the results folder's names, atomic writes, PLY codec, writers and the one reader ---
# Open3D only here: it proves that other tools read our map.ply with its attributes.
pgff_add_test(NAME test_results
  SOURCES results/atomic_file_test.cc results/ply_test.cc results/pose_covariance_csv_test.cc
          results/folder_test.cc
  DEPS pgff::results Open3D::Open3D)

pgff_add_test(NAME test_sim_lidar SOURCES sim/lidar_sim_test.cc sim/sequence_test.cc sim/sequence_path_test.cc
  DEPS pgff::sim pgff::eval nlohmann_json::nlohmann_json)

pgff_add_test(NAME test_loaders
  SOURCES loaders/sim_format_test.cc loaders/sim_roundtrip_test.cc loaders/loader_fixtures.cc
          loaders/export_roundtrip_test.cc loaders/inspect_test.cc loaders/kitti_raw_test.cc loaders/kitti_test.cc
          loaders/nclt_test.cc loaders/point_cloud_folder_test.cc loaders/real_data_test.cc
          loaders/lidar_only_real_test.cc loaders/pcd_file_test.cc
  DEPS pgff::loaders pgff::lie pgff::odometry Open3D::Open3D)
# pcd_file_test.cc: the PCD reader is a private header of the loaders (cloud_folder/pcd_file.h).
target_include_directories(test_loaders PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)

pgff_add_test(NAME test_sim_motion
  SOURCES sim/motion_test.cc sim/imu_synth_test.cc sim/kitti_motion_test.cc
  DEPS pgff::sim_motion pgff::lie)

pgff_add_test(NAME test_sim_worlds
  SOURCES sim/worlds_test.cc sim/worlds_kinds_test.cc sim/mesh_builder_test.cc sim/worlds_path_test.cc
  DEPS pgff::sim_worlds)

pgff_add_test(NAME test_map
  SOURCES map/knn_test.cc map/local_map_test.cc map/plane_test.cc map/voxel_hash_index_test.cc
  DEPS pgff::map TBB::tbb)

pgff_add_test(NAME test_imu
  SOURCES imu/state_layout_test.cc imu/propagation_step_test.cc imu/propagation_test.cc
          imu/covariance_monte_carlo_test.cc imu/initializer_test.cc imu/deskew_test.cc
  DEPS pgff::imu pgff::sim pgff::sim_motion)

pgff_add_test(NAME test_odometry SOURCES odometry/iekf_test.cc odometry/motion_model_test.cc odometry/preprocess_test.cc
              DEPS pgff::odometry)
pgff_add_test(NAME test_odometry_e2e SOURCES odometry/lio_test.cc DEPS pgff::odometry pgff::sim pgff::eval
  LABELS e2e)

pgff_add_test(NAME test_features SOURCES features/pgff_weighting_test.cc DEPS pgff::features)

# --- graph and mapping modules ---
pgff_add_test(NAME test_graph
  SOURCES graph/pose_graph_test.cc graph/information_test.cc graph/keyframes_test.cc
          graph/frame_correction_test.cc graph/params_test.cc
  DEPS pgff::graph Ceres::ceres)
# White-box: the Ceres residual functor is private to the module.
target_include_directories(test_graph PRIVATE ${PROJECT_SOURCE_DIR}/src/graph)
pgff_add_test(NAME test_mapping
  SOURCES mapping/global_map_test.cc mapping/loop_map_test.cc
  DEPS pgff::mapping)

# --- render (issue 8): run with DISPLAY unset; OSMesa needs no display ---
pgff_add_test(NAME test_render
  SOURCES render/renderer_test.cc render/colormap_test.cc render/figures_test.cc
          render/synthetic_results.cc
  DEPS pgff::render pgff::eval fmt::fmt)
pgff_add_test(NAME test_render_e2e SOURCES render/browser_test.cc render/synthetic_results.cc
  DEPS pgff::render pgff::eval fmt::fmt LABELS e2e)
# --- end render ---

pgff_add_test(NAME test_loop
  SOURCES loop/synthetic_scene.cc loop/scan_context_test.cc loop/hypothesis_manager_test.cc
          loop/verification_test.cc loop/evidence_test.cc loop/loop_closer_test.cc
  DEPS pgff::loop pgff::results OpenMP::OpenMP_CXX)

# --- experiments (issue 9): Wilcoxon, suites, tables of `pgff bench`; the e2e test runs the binary ---
pgff_add_test(NAME test_experiments
  SOURCES experiments/wilcoxon_test.cc experiments/tables_test.cc experiments/synthetic_bench.cc
  DEPS pgff::experiments fmt::fmt)
if(TARGET pgff)
  pgff_add_test(NAME test_experiments_e2e SOURCES experiments/bench_e2e_test.cc DEPS nlohmann_json::nlohmann_json
    LABELS e2e)
  target_compile_definitions(test_experiments_e2e PRIVATE PGFF_BINARY="$<TARGET_FILE:pgff>")
  add_dependencies(test_experiments_e2e pgff)
endif()

# --- pipeline: the loop-closure path of MappingSession on synthetic revisits (tests/pipeline) ---
pgff_add_test(NAME test_mapping_session
  SOURCES pipeline/mapping_session_test.cc pipeline/revisit_fixture.cc loop/synthetic_scene.cc
  DEPS pgff::pipeline pgff::eval LABELS e2e)

# --- pipeline: MapSequence on a simulated walk held in memory (bad input mid-way, determinism) ---
pgff_add_test(NAME test_pipeline SOURCES pipeline/map_sequence_test.cc DEPS pgff::pipeline pgff::results pgff::sim)

# --- pipeline: MappingWorker, the back end's thread (src/pipeline/mapping_worker.h) ---
pgff_add_test(NAME test_mapping_worker SOURCES pipeline/mapping_worker_test.cc DEPS pgff::pipeline)
target_include_directories(test_mapping_worker PRIVATE ${PROJECT_SOURCE_DIR}/src/pipeline)

# --- pipeline: RunToFolder on a simulated sequence on disk, clean and truncated mid-way (results folder) ---
pgff_add_test(NAME test_pipeline_folder SOURCES pipeline/interrupted_folder_test.cc
  DEPS pgff::app pgff::results pgff::loaders pgff::sim)

# --- architecture: every #include "pgff/<module>/..." follows cmake/module_graph.txt (no compile needed) ---
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.module_graph
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_module_graph.py
          --root ${PROJECT_SOURCE_DIR})
add_test(NAME architecture.checker
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_module_graph_test.py)
set_tests_properties(architecture.module_graph architecture.checker PROPERTIES LABELS unit)
# --- end architecture ---

# --- loaders: logs (issue 18): topic choice, frame assembly, and the export -> read -> run round trip ---
pgff_add_test(NAME test_log_frames SOURCES loaders/log_frames_test.cc DEPS pgff::loaders)
target_include_directories(test_log_frames PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
pgff_add_test(NAME test_log_export SOURCES loaders/log_export_test.cc loaders/loader_fixtures.cc
  DEPS pgff::app pgff::loaders pgff::sim pgff::results pgff::lie)
# ROS 2 bags (sqlite3, MCAP) and CDR (issue 18). sqlite3 directly too: the tests build broken .db3 files.
find_package(SQLite3 REQUIRED)
pgff_add_test(NAME test_ros2_bag
  SOURCES loaders/ros2_bag_test.cc loaders/mcap_test.cc loaders/cdr_test.cc
  DEPS pgff::loaders SQLite::SQLite3)
target_include_directories(test_ros2_bag PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
pgff_add_test(NAME test_velodyne SOURCES loaders/velodyne_test.cc loaders/velodyne_synthetic_test.cc DEPS pgff::loaders)
target_include_directories(test_velodyne PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
pgff_add_test(NAME test_nebula_pcd SOURCES loaders/nebula_pcd_test.cc loaders/nebula_rules_test.cc DEPS pgff::loaders)
target_include_directories(test_nebula_pcd PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
pgff_add_test(NAME test_ouster
  SOURCES loaders/ouster_test.cc loaders/ouster_real_test.cc loaders/ouster_digest_test.cc loaders/md5.cc
  DEPS pgff::loaders nlohmann_json::nlohmann_json)
target_include_directories(test_ouster PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
# --- logs: sensor_msgs/PointCloud2 <-> Scan and the sweep assembler (issue 18) ---
pgff_add_test(NAME test_pointcloud2
  SOURCES loaders/pointcloud2_test.cc loaders/pointcloud2_layout_test.cc loaders/sweep_assembler_test.cc
          loaders/pointcloud2_real_test.cc loaders/pointcloud2_builder.cc
  DEPS pgff::loaders)
target_include_directories(test_pointcloud2 PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
# --- ROS 1 bags: reader, writer, ROS 1 message serialization (private headers of data_loaders/src) ---
pgff_add_test(NAME test_rosbag1
  SOURCES loaders/rosbag1_test.cc loaders/rosbag1_errors_test.cc loaders/ros1_serialization_test.cc
  DEPS pgff::loaders)
target_include_directories(test_rosbag1 PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
# --- batch (issue 24): the plan, Slurm scripts and map residual; the e2e tests run the binary ---
pgff_add_test(NAME test_batch SOURCES batch/batch_plan_test.cc DEPS pgff::batch pgff::mapping)
if(TARGET pgff)
  pgff_add_test(NAME test_batch_e2e SOURCES batch/batch_e2e_test.cc batch/slurm_batch_test.cc
                batch/batch_test_util.cc DEPS nlohmann_json::nlohmann_json fmt::fmt LABELS e2e)
  target_compile_definitions(test_batch_e2e PRIVATE PGFF_BINARY="$<TARGET_FILE:pgff>"
                             PGFF_SLURM_CLUSTER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/batch/slurm_cluster.sh")
  add_dependencies(test_batch_e2e pgff)
endif()
pgff_add_test(NAME test_real_logs SOURCES loaders/real_logs_test.cc DEPS pgff::loaders)
target_include_directories(test_real_logs PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
# --- viewer (issue 23): the scene model without a display; the window and screenshots under Xvfb ---
if(TARGET pgff::viewer)
  pgff_add_test(NAME test_viewer SOURCES viewer/display_model_test.cc viewer/scene_test.cc viewer/picking_test.cc viewer/input_scan_test.cc
    render/synthetic_results.cc
    DEPS pgff::viewer pgff::results fmt::fmt)
endif()
if(TARGET pgff::viewer AND TARGET pgff)
  pgff_add_test(NAME test_viewer_e2e SOURCES viewer/xvfb_test.cc viewer/xvfb_server.cc render/synthetic_results.cc
    DEPS pgff::viewer pgff::results pgff::render nlohmann_json::nlohmann_json fmt::fmt LABELS e2e)
  target_compile_definitions(test_viewer_e2e PRIVATE PGFF_BINARY="$<TARGET_FILE:pgff>")
  add_dependencies(test_viewer_e2e pgff)
endif()
# --- issue 25: the defects of the hostile-user round as regression tests (library calls) ---
pgff_add_test(NAME test_reliability SOURCES loaders/reliability_test.cc
  DEPS pgff::app pgff::loaders pgff::results Open3D::Open3D)
target_include_directories(test_reliability PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
if(TARGET pgff)
  pgff_add_test(NAME test_reliability_e2e SOURCES loaders/reliability_e2e_test.cc
                DEPS nlohmann_json::nlohmann_json LABELS e2e)
  target_compile_definitions(test_reliability_e2e PRIVATE PGFF_BINARY="$<TARGET_FILE:pgff>")
  add_dependencies(test_reliability_e2e pgff)
endif()
# --- issue 19: scan statistics of `pgff inspect --stats` (eval core; loaders aggregation, real data) ---
pgff_add_test(NAME test_scan_stats SOURCES eval/scan_stats_test.cc eval/scan_stats_real_test.cc DEPS pgff::eval)
pgff_add_test(NAME test_inspect_stats SOURCES loaders/inspect_stats_test.cc DEPS pgff::loaders)
# --- issue 20: the realism layer of the worlds (clutter, glass, crowds); level 0 = the ideal worlds ---
pgff_add_test(NAME test_sim_realism SOURCES sim/worlds_realism_test.cc DEPS pgff::sim)
target_include_directories(test_sim_realism PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)
pgff_add_test(NAME test_sim_realism_e2e SOURCES sim/worlds_realism_world_test.cc DEPS pgff::sim pgff::loaders
  LABELS e2e)

# Issue 20 (wip/routes): kilometre routes, degenerate worlds, handheld yaw bursts, the rebuilt suites.
pgff_add_test(NAME test_routes
  SOURCES sim/routes_test.cc sim/degenerate_worlds_test.cc sim/yaw_burst_test.cc experiments/suites_test.cc
  DEPS pgff::sim_worlds pgff::sim_motion pgff::experiments fmt::fmt)

# --- sim: IMU and platform errors of issue 19 (scale, coupling, g-sensitivity, Gauss-Markov, vibration,
# quantisation; time offset and extrinsic error; the manifest's truth block is never read back) ---
pgff_add_test(NAME test_sim_imu_errors SOURCES sim/imu_errors_test.cc sim/vibrated_trajectory_test.cc
  DEPS pgff::sim_motion pgff::lie)
pgff_add_test(NAME test_sim_platform_errors SOURCES sim/platform_errors_test.cc
  DEPS pgff::sim pgff::loaders pgff::lie nlohmann_json::nlohmann_json)
# --- issue 19 (wip/lidarerr): the LiDAR sensor error model ---
pgff_add_test(NAME test_sim_lidar_errors
  SOURCES sim/lidar_errors_test.cc sim/lidar_errors_noise_test.cc sim/lidar_errors_sequence_test.cc
  DEPS pgff::sim pgff::loaders nlohmann_json::nlohmann_json)
pgff_add_test(NAME test_sim_lidar_calibration SOURCES sim/lidar_calibration_test.cc
  DEPS pgff::sim pgff::eval pgff::loaders LABELS e2e)

# --- issue 22 (wip/pgffspeed): the PGFF weighting fast paths against the literal computations ---
pgff_add_test(NAME test_features_speed SOURCES features/pgff_speed_test.cc DEPS pgff::features TBB::tbb)
target_include_directories(test_features_speed PRIVATE ${PROJECT_SOURCE_DIR}/src/features)
pgff_add_test(NAME test_features_map_surprise SOURCES features/map_surprise_test.cc DEPS pgff::features TBB::tbb)
# --- issue 21: the STD place-recognition front end ---
pgff_add_test(NAME test_loop_std SOURCES loop/synthetic_scene.cc loop/std_test.cc DEPS pgff::loop)
pgff_add_test(NAME test_loop_std_e2e SOURCES loop/synthetic_scene.cc loop/std_loop_closer_test.cc
  DEPS pgff::loop LABELS e2e)
if(TARGET pgff)
  pgff_add_test(NAME test_loop_std_cli_e2e SOURCES loop/std_cli_e2e_test.cc DEPS nlohmann_json::nlohmann_json
    LABELS e2e ONE_PROCESS)
  # Loops the 70 s campus drive commits with STD (measured; 0 would only check that it runs).
  target_compile_definitions(test_loop_std_cli_e2e PRIVATE PGFF_BINARY="$<TARGET_FILE:pgff>" PGFF_STD_E2E_MIN_LOOPS=1)
  add_dependencies(test_loop_std_cli_e2e pgff)
endif()

# --- issue 21 (wip/loopedge): honest edge information, cached GICP inputs, map quality ---
pgff_add_test(NAME test_loopedge
  SOURCES graph/loop_edge_test.cc loop/registration_cloud_test.cc loop/synthetic_scene.cc
          mapping/map_quality_test.cc
  DEPS pgff::graph pgff::loop pgff::mapping Ceres::ceres)
# --- issue 20 (wip/harder): clutter_level 2 (dense verges, small leaves), varying LiDAR timing ---
pgff_add_test(NAME test_sim_harder SOURCES sim/worlds_dense_test.cc DEPS pgff::sim pgff::loaders)
target_include_directories(test_sim_harder PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)
# --- merge (issue 24): multi-session maps of simulated campus sessions through the binary ---
if(TARGET pgff)
  pgff_add_test(NAME test_merge_e2e SOURCES merge/merge_e2e_test.cc merge/alignment_error.cc batch/batch_test_util.cc
                DEPS pgff::common pgff::results nlohmann_json::nlohmann_json fmt::fmt LABELS e2e ONE_PROCESS)
  target_compile_definitions(test_merge_e2e PRIVATE PGFF_BINARY="$<TARGET_FILE:pgff>")
  add_dependencies(test_merge_e2e pgff)
endif()
# --- merge (issue 24): the cross-session consistency evidence and the merge parameters ---
pgff_add_test(NAME test_merge SOURCES merge/loop_consistency_test.cc merge/session_route_test.cc
          merge/loop_refinement_test.cc loop/synthetic_scene.cc
  DEPS pgff::merge pgff::sim)

# --- issue 22 (wip/pgffacc): the degeneracy-aware information on scenes with known free directions ---
pgff_add_test(NAME test_degeneracy SOURCES features/degeneracy_test.cc DEPS pgff::features pgff::odometry)

# --- issue 21 (wip/evidence): evidence that discriminates (eq 21), the odometry prior on T_rel ---
pgff_add_test(NAME test_loop_evidence
  SOURCES loop/evidence_alias_test.cc loop/synthetic_scene.cc
  DEPS pgff::loop)

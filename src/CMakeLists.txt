configure_file(common/version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/common/version.cc @ONLY)

pgff_add_module(NAME common
  SOURCES common/csv.cc common/error.cc common/rng.cc common/scan.cc common/sensor_params.cc common/text_table.cc
          common/time.cc common/trajectory.cc ${CMAKE_CURRENT_BINARY_DIR}/common/version.cc
          common/text_lines.cc common/trajectory_io.cc common/tum_io.cc common/kitti_io.cc
          common/input_file.cc common/euroc_io.cc
  DEPS Eigen3::Eigen fmt::fmt)

# Modules whose algorithms come with later issues; today they hold their parameter structs.
pgff_add_module(NAME imu
  SOURCES imu/params.cc imu/state_layout.cc imu/propagation_step.cc imu/propagation.cc imu/deskew.cc
          imu/initializer.cc
  DEPS pgff::common pgff::lie)
pgff_add_module(NAME map SOURCES map/params.cc map/voxel_hash_index.cc map/voxel_block_index.cc map/local_map.cc map/local_map_search.cc
  DEPS pgff::common PRIVATE_DEPS TBB::tbb)
pgff_add_module(NAME features
  SOURCES features/params.cc features/surprise.cc features/consensus.cc features/pgff_weighting.cc
          features/surprise_cells.cc features/surprise_map.cc features/scan_knn.cc features/degeneracy.cc
  DEPS pgff::common pgff::lie pgff::imu pgff::map PRIVATE_DEPS TBB::tbb)
pgff_add_module(NAME odometry
  SOURCES odometry/params.cc odometry/gnc.cc odometry/iekf.cc odometry/lio.cc odometry/motion_model.cc
          odometry/preprocess.cc
  DEPS pgff::common pgff::lie pgff::imu pgff::map pgff::features)
pgff_add_module(NAME loop
  SOURCES loop/params.cc loop/scan_context.cc loop/verification.cc loop/evidence.cc loop/hypothesis_manager.cc
          loop/loop_closer.cc loop/loop_audit.cc
          loop/std_params.cc loop/std_planes.cc loop/std_keypoints.cc loop/std_triangles.cc loop/std_geometry.cc
          loop/std_database.cc loop/place_recognition.cc
          loop/registration_cloud.cc
  DEPS pgff::common pgff::lie PRIVATE_DEPS Open3D::Open3D OpenMP::OpenMP_CXX)
pgff_add_module(NAME graph
  SOURCES graph/params.cc graph/keyframe_selector.cc graph/keyframe_scan.cc graph/keyframe_store.cc graph/information.cc
          graph/pose_graph.cc graph/frame_correction.cc
  DEPS pgff::common pgff::lie PRIVATE_DEPS Ceres::ceres)
pgff_add_module(NAME mapping
  SOURCES mapping/params.cc mapping/attributed_cloud.cc mapping/voxel_accumulator.cc mapping/global_map.cc
          mapping/map_quality.cc
  DEPS pgff::common pgff::lie pgff::graph PRIVATE_DEPS Open3D::Open3D)
# The results folder (DESIGN.md 5 and 8): file names, writers (atomic), the one PLY codec, the one reader.
pgff_add_module(NAME results
  SOURCES results/layout.cc results/atomic_file.cc results/ply_writer.cc results/ply_reader.cc
          results/loops_csv.cc results/pose_covariance_csv.cc results/results_writer.cc results/folder.cc
  DEPS pgff::common pgff::lie pgff::eval pgff::odometry pgff::loop pgff::mapping nlohmann_json::nlohmann_json
       fmt::fmt)
# A whole run as a library call (MapSequence) into a ResultsSink; the config struct and SequenceSource.
pgff_add_module(NAME pipeline
  SOURCES pipeline/mapping_session.cc pipeline/odometry_setup.cc pipeline/run_plan.cc pipeline/map_sequence.cc
          pipeline/input_guards.cc pipeline/mapping_worker.cc
  DEPS pgff::common pgff::features pgff::odometry pgff::loop pgff::graph pgff::mapping pgff::eval
       nlohmann_json::nlohmann_json
  PRIVATE_DEPS TBB::tbb)

# App layer (DESIGN.md 1.1): config loading with the embedded sensor presets, progress reporting.
set(PGFF_PRESET_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/app/presets/hdl32.yaml
  ${CMAKE_CURRENT_SOURCE_DIR}/app/presets/hdl64.yaml
  ${CMAKE_CURRENT_SOURCE_DIR}/app/presets/vlp16.yaml
  ${CMAKE_CURRENT_SOURCE_DIR}/app/presets/os1-64.yaml)
set(PGFF_PRESETS_CC ${CMAKE_CURRENT_BINARY_DIR}/app/presets_embedded.cc)
string(REPLACE ";" "|" PGFF_PRESET_ARG "${PGFF_PRESET_FILES}")
add_custom_command(OUTPUT ${PGFF_PRESETS_CC}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${PGFF_PRESETS_CC} "-DPRESETS=${PGFF_PRESET_ARG}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  DEPENDS ${PGFF_PRESET_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  COMMENT "Embedding sensor presets" VERBATIM)
pgff_add_module(NAME app
  SOURCES app/config.cc app/config_yaml.cc app/presets.cc app/progress.cc app/folder_sink.cc app/run_folder.cc
          app/output_folder.cc
          app/evaluate_run.cc app/drift_fit.cc ${PGFF_PRESETS_CC}
  DEPS pgff::common pgff::imu pgff::map pgff::features pgff::odometry pgff::loop pgff::graph
       pgff::mapping pgff::eval pgff::results pgff::pipeline pgff::loaders pgff::sim nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp)

# --- lie module (appended by its author) ---
pgff_add_module(NAME lie SOURCES lie/so3.cc lie/se3.cc DEPS pgff::common)
# --- eval module (appended by its author) ---
pgff_add_module(NAME eval
  SOURCES eval/align.cc eval/association.cc eval/kitti.cc eval/metrics.cc eval/pairs.cc
          eval/loop_metrics.cc eval/nees.cc eval/drift_covariance.cc eval/run_metrics.cc
  DEPS pgff::common pgff::lie nlohmann_json::nlohmann_json)
# --- eval: scan statistics of `pgff inspect --stats` (issue 19; appended by its author) ---
target_sources(pgff_eval PRIVATE eval/scan_stats.cc eval/scan_stats_ground.cc eval/scan_stats_neighbourhood.cc
               eval/scan_stats_edges.cc eval/scan_rings.cc)
# --- sim: LiDAR models, Embree ray casting, scan simulation ---
pgff_add_module(NAME sim
  SOURCES sim/lidar_model.cc sim/raycaster.cc sim/lidar_sim.cc sim/revisits.cc sim/sequence.cc sim/session_route.cc
          sim/sensor_errors.cc sim/lidar_measure.cc
  DEPS pgff::common pgff::lie pgff_sim_worlds pgff_sim_motion
  PRIVATE_DEPS embree TBB::tbb)
# --- sim_motion: C2 trajectories (route, poses) and IMU synthesis (appended by its author) ---
pgff_add_module(NAME sim_motion MODULE sim
  SOURCES sim/cubic_bspline.cc sim/imu_synth.cc sim/kitti_trajectory.cc sim/route_params.cc sim/route_path.cc
          sim/route_profile.cc sim/route_trajectory.cc sim/spline_trajectory.cc
          sim/imu_errors.cc sim/platform_errors.cc  # issue 19: IMU and platform errors
          sim/vibrated_trajectory.cc  # issue 20: vibration as motion of the rig
  DEPS pgff::common pgff::lie)
# --- sim_worlds module (appended by its author) ---
pgff_add_module(NAME sim_worlds MODULE sim
  SOURCES sim/world.cc sim/mesh_builder.cc sim/mesh_ground.cc sim/worlds_common.cc sim/worlds_route.cc
          sim/worlds_clearance.cc sim/worlds_outdoor.cc sim/worlds_streets.cc sim/worlds_corridor.cc
          sim/worlds_open.cc sim/worlds_mixed.cc sim/worlds_campus.cc sim/worlds_dynamic.cc
          sim/worlds_path.cc sim/worlds_path_index.cc sim/worlds_path_street.cc sim/worlds_path_walls.cc
          sim/worlds_clutter.cc sim/worlds_clutter_scatter.cc sim/worlds_clutter_shapes.cc sim/worlds_crowd.cc
          sim/worlds_degenerate.cc  # issue 20 (wip/routes): tunnel, field, bays
  DEPS pgff::common)
# --- experiments: suites, statistics and tables of `pgff bench` (issue 9) ---
pgff_add_module(NAME experiments
  SOURCES experiments/suite.cc experiments/suite_catalogue.cc  # suite_catalogue: issue 20 (wip/routes)
          experiments/wilcoxon.cc experiments/table.cc experiments/run_record.cc
          experiments/bench_data.cc experiments/tables_odometry.cc experiments/tables_loops.cc
          experiments/tables_runtime.cc
          experiments/bench_folder.cc experiments/bench_runner.cc experiments/bench_summary.cc
          experiments/bench_sequences.cc experiments/subprocess.cc
  DEPS pgff::common pgff::results pgff::app nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE_DEPS pgff::loaders pgff::sim pgff::render)
# The suite's kitti_gt trajectories when neither --shared-data nor $PGFF_SHARED_DATA_DIR is given.
target_compile_definitions(pgff_experiments PRIVATE PGFF_SHARED_DATA_DIR_DEFAULT="${PGFF_SHARED_DATA_DIR}")
# --- batch: `pgff batch` over many logs, locally or as a Slurm job array, and its summary (issue 24) ---
pgff_add_module(NAME batch
  SOURCES batch/batch_plan.cc batch/batch_runner.cc batch/batch_summary.cc batch/batch_html.cc
          batch/slurm.cc batch/batch_merge.cc
  DEPS pgff::common pgff::results pgff::experiments pgff::merge nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE_DEPS pgff::app pgff::render Open3D::Open3D)

# --- merge: `pgff merge`, multi-session maps from results folders (issue 24) ---
pgff_add_module(NAME merge
  SOURCES merge/session.cc merge/session_index.cc merge/cross_session.cc merge/loop_consistency.cc
          merge/merge_graph.cc merge/merge_outputs.cc
  DEPS pgff::common pgff::lie pgff::loop pgff::graph pgff::mapping pgff::pipeline pgff::results
       nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE_DEPS pgff::app pgff::loaders pgff::imu pgff::odometry)

# Google Benchmark binaries (speed is measured here, never asserted in tests).

# --- eval module ---
add_executable(bench_eval bench_eval.cc)
target_link_libraries(bench_eval PRIVATE pgff::eval benchmark::benchmark)
target_compile_definitions(bench_eval PRIVATE PGFF_SHARED_DATA_DIR="${PGFF_SHARED_DATA_DIR}")
pgff_set_warnings(bench_eval)

# --- map module (Open3D only here, as the KD-tree the local map is measured against) ---
add_executable(bench_map bench_map.cc)
target_link_libraries(bench_map PRIVATE pgff::map benchmark::benchmark Open3D::Open3D)
pgff_set_warnings(bench_map)

# --- sim module (Open3D only here, as the RaycastingScene our Embree ray casting is measured against; Embree
# directly for the stream and packet variants of the same casts) ---
add_executable(bench_sim bench_sim.cc)
target_link_libraries(bench_sim PRIVATE pgff::sim embree TBB::tbb benchmark::benchmark Open3D::Open3D)
pgff_set_warnings(bench_sim)

add_executable(bench_imu bench_imu.cc)
target_link_libraries(bench_imu PRIVATE pgff::imu benchmark::benchmark)
pgff_set_warnings(bench_imu)

# --- loaders ---
add_executable(bench_loaders bench_loaders.cc)
# CloudFile/*: pgff's PCD/PLY readers (a private header of the loaders) against Open3D's, the baseline.
target_link_libraries(bench_loaders PRIVATE pgff::loaders benchmark::benchmark fmt::fmt Open3D::Open3D)
target_include_directories(bench_loaders PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
target_compile_definitions(bench_loaders PRIVATE PGFF_SHARED_DATA_DIR="${PGFF_SHARED_DATA_DIR}")
pgff_set_warnings(bench_loaders)

# --- mapping: global map build and PLY export ---
add_executable(bench_mapping bench_mapping.cc)
target_link_libraries(bench_mapping PRIVATE pgff::mapping pgff::results benchmark::benchmark)
pgff_set_warnings(bench_mapping)

# --- render (issue 8): OSMesa map rendering and a full report; the synthetic results folder of the tests ---
add_executable(bench_render bench_render.cc ${PROJECT_SOURCE_DIR}/tests/render/synthetic_results.cc
  ${PROJECT_SOURCE_DIR}/tests/support/temp_dirs.cc)
target_include_directories(bench_render PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bench_render PRIVATE pgff::render pgff::eval benchmark::benchmark fmt::fmt)
pgff_set_warnings(bench_render)
# --- end render ---

# --- loop: Scan Context, evidence per hypothesis, Bayes update, verification; the loop tests' scenes ---
add_executable(bench_loop bench_loop.cc ${PROJECT_SOURCE_DIR}/tests/loop/synthetic_scene.cc)
target_link_libraries(bench_loop PRIVATE pgff::loop benchmark::benchmark)
pgff_set_warnings(bench_loop)

# --- odometry (issues 4 and 5): per-frame time and module breakdown of each method on simulated scans ---
add_executable(bench_odometry bench_odometry.cc)
target_link_libraries(bench_odometry PRIVATE pgff::app pgff::odometry pgff::sim TBB::tbb benchmark::benchmark)
target_compile_definitions(bench_odometry PRIVATE PGFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pgff_set_warnings(bench_odometry)

# --- loaders: log readers (issue 18), MB/s and frames/s of bags, MCAP and pcaps ---
add_executable(bench_logs bench_logs.cc)
target_link_libraries(bench_logs PRIVATE pgff::loaders benchmark::benchmark fmt::fmt)
target_include_directories(bench_logs PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
target_compile_definitions(bench_logs PRIVATE PGFF_SHARED_DATA_DIR="${PGFF_SHARED_DATA_DIR}")
pgff_set_warnings(bench_logs)
# --- ROS 2 logs (issue 18): MCAP reading speed; private loader headers ---
add_executable(bench_mcap bench_mcap.cc)
target_link_libraries(bench_mcap PRIVATE pgff::loaders benchmark::benchmark fmt::fmt)
target_include_directories(bench_mcap PRIVATE ${PROJECT_SOURCE_DIR}/data_loaders/src)
pgff_set_warnings(bench_mcap)

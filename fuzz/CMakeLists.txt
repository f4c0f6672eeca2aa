# libFuzzer harnesses, one per reader (scripts/fuzz.sh builds and runs them in build-fuzz/; never part of
# the default build). Only the readers and what they call are compiled, from the module sources below, with
# coverage instrumentation, ASan and UBSan: the numerical core is not needed to parse a file, and leaving it
# out keeps the clang build a few minutes on 2 cores. A link error after a reader starts calling new code
# means a file is missing from these lists.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PGFF_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "-DCMAKE_C_COMPILER=clang, as scripts/fuzz.sh does")
endif()

# Unity batches: the readers share their headers (Eigen, fmt, the message types) and the inline code those
# instantiate, which each translation unit otherwise parses, instruments and compiles again; batching cuts
# that repeated work (fuzz/README.md has the times). Same sanitizers and coverage; fuzz.sh --smoke turns it on.
option(PGFF_FUZZ_UNITY_BUILD "Compile the fuzz libraries and fuzz_all in unity batches (the smoke build)" OFF)
set(PGFF_FUZZ_UNITY_BATCH 8 CACHE STRING
    "Sources per unity batch with PGFF_FUZZ_UNITY_BUILD (smaller: more batches to build in parallel)")

set(PGFF_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                    -gline-tables-only)

set(core ${PROJECT_SOURCE_DIR}/src)
set(ld ${PROJECT_SOURCE_DIR}/data_loaders/src)
set(PGFF_FUZZ_READER_SOURCES
  ${core}/common/csv.cc ${core}/common/error.cc ${core}/common/rng.cc ${core}/common/scan.cc
  ${core}/common/sensor_params.cc ${core}/common/text_table.cc ${core}/common/time.cc
  ${core}/common/trajectory.cc ${CMAKE_BINARY_DIR}/src/common/version.cc ${core}/common/text_lines.cc
  ${core}/common/trajectory_io.cc ${core}/common/tum_io.cc ${core}/common/kitti_io.cc ${core}/common/input_file.cc
  ${core}/common/euroc_io.cc
  ${core}/lie/so3.cc ${core}/lie/se3.cc
  ${core}/results/ply_reader.cc
  ${ld}/common/binary_io.cc ${ld}/common/point_time.cc
  ${ld}/kitti/kitti_bin.cc ${ld}/kitti/kitti_calib.cc ${ld}/nclt/nclt_decode.cc ${ld}/sim/sim_format.cc
  ${ld}/cloud_folder/cloud_file.cc ${ld}/cloud_folder/pcd_file.cc
  ${ld}/bag/crc32.cc ${ld}/bag/decompress.cc ${ld}/bag/log_reader.cc
  ${ld}/bag/mcap_records.cc ${ld}/bag/mcap_scan.cc ${ld}/bag/mcap_summary.cc ${ld}/bag/mcap_reader.cc
  ${ld}/bag/mcap_writer.cc ${ld}/bag/sqlite_db.cc ${ld}/bag/ros2_sqlite_reader.cc
  ${ld}/bag/rosbag1_records.cc ${ld}/bag/rosbag1_file.cc ${ld}/bag/rosbag1_reader.cc ${ld}/bag/rosbag1_index.cc
  ${ld}/bag/rosbag1_writer.cc
  ${ld}/msgs/decode.cc ${ld}/msgs/tf_encode.cc ${ld}/msgs/cdr_stream.cc ${ld}/msgs/cdr.cc
  ${ld}/msgs/cdr_definitions.cc ${ld}/msgs/ros1_serialization.cc ${ld}/msgs/ros1_encode.cc
  ${ld}/logs/pointcloud2_layout.cc ${ld}/logs/pointcloud2_scan.cc ${ld}/logs/azimuth.cc
  ${ld}/packets/pcap_reader.cc
  ${ld}/packets/velodyne_calibration.cc ${ld}/packets/velodyne_calibration_io.cc ${ld}/packets/velodyne_packet.cc
  ${ld}/packets/velodyne_geometry.cc ${ld}/packets/velodyne_decoder.cc ${ld}/packets/velodyne_decoder_output.cc
  ${ld}/packets/velodyne_nebula.cc ${ld}/packets/velodyne_nebula_vlp32.cc ${ld}/packets/velodyne_nebula_sweep.cc
  ${ld}/packets/ouster_metadata.cc ${ld}/packets/ouster_packet.cc ${ld}/packets/ouster_decoder.cc)

# The YAML config loader with its embedded presets (the same generation step as src/CMakeLists.txt's).
set(preset_files ${core}/app/presets/hdl32.yaml ${core}/app/presets/hdl64.yaml ${core}/app/presets/vlp16.yaml
                 ${core}/app/presets/os1-64.yaml)
set(presets_cc ${CMAKE_CURRENT_BINARY_DIR}/presets_embedded.cc)
string(REPLACE ";" "|" preset_arg "${preset_files}")
add_custom_command(OUTPUT ${presets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${presets_cc} "-DPRESETS=${preset_arg}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  DEPENDS ${preset_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake VERBATIM)
# Validation calls each module's parameter checks.
set(PGFF_FUZZ_CONFIG_SOURCES ${core}/app/config.cc ${core}/app/config_yaml.cc ${core}/app/presets.cc ${presets_cc}
  ${core}/imu/params.cc ${core}/map/params.cc ${core}/features/params.cc ${core}/odometry/params.cc
  ${core}/odometry/motion_model.cc ${core}/loop/params.cc ${core}/loop/std_params.cc ${core}/graph/params.cc
  ${core}/mapping/params.cc
  ${core}/eval/drift_covariance.cc ${core}/eval/nees.cc ${core}/eval/metrics.cc
  ${core}/eval/association.cc ${core}/eval/align.cc ${core}/eval/pairs.cc)

find_package(SQLite3 REQUIRED)
find_package(BZip2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

# Sources whose file-local names (anonymous namespace) repeat another reader's, compiled alone in a unity
# build. A "redefinition of" error in the smoke build after a reader gains a helper means one more belongs
# here (the reader's own build never sees it).
set(PGFF_FUZZ_UNITY_ALONE ${ld}/bag/rosbag1_writer.cc ${ld}/packets/velodyne_calibration_io.cc
    ${ld}/packets/velodyne_packet.cc ${ld}/packets/velodyne_nebula_vlp32.cc ${ld}/cloud_folder/pcd_file.cc)
set_source_files_properties(${PGFF_FUZZ_UNITY_ALONE} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
function(pgff_fuzz_unity target)
  if(PGFF_FUZZ_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${PGFF_FUZZ_UNITY_BATCH})
  endif()
endfunction()

# Every module's include root (build-dir symlinks made by pgff_add_module) and the loaders' private headers.
file(GLOB module_roots LIST_DIRECTORIES true ${CMAKE_BINARY_DIR}/module_include/*)
function(pgff_fuzz_library name)
  add_library(${name} STATIC ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link ${PGFF_FUZZ_FLAGS})
  target_include_directories(${name} PUBLIC ${module_roots} ${ld} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json yaml-cpp
    Open3D::Open3D SQLite::SQLite3 BZip2::BZip2 PkgConfig::ZSTD PkgConfig::LZ4)
  pgff_fuzz_unity(${name})
endfunction()
pgff_fuzz_library(pgff_fuzz_readers ${PGFF_FUZZ_READER_SOURCES} ${ld}/sim/sim_source.cc fuzz_input.cc
                  decode_message.cc)
pgff_fuzz_library(pgff_fuzz_config ${PGFF_FUZZ_CONFIG_SOURCES})

# pgff_add_fuzzer(NAME <name> [CONFIG]): fuzz_<name> from <name>_fuzzer.cc.
function(pgff_add_fuzzer)
  cmake_parse_arguments(ARG "CONFIG" "NAME" "" ${ARGN})
  set(target fuzz_${ARG_NAME})
  add_executable(${target} ${ARG_NAME}_fuzzer.cc)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${PGFF_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${PGFF_FUZZ_FLAGS})
  target_link_libraries(${target} PRIVATE pgff_fuzz_readers)
  if(ARG_CONFIG)
    target_link_libraries(${target} PRIVATE pgff_fuzz_config pgff_fuzz_readers)
  endif()
  pgff_set_warnings(${target})
  set_property(GLOBAL APPEND PROPERTY PGFF_FUZZERS ${target})
  set_property(GLOBAL APPEND PROPERTY PGFF_FUZZ_NAMES ${ARG_NAME})
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/harnesses.cmake)

get_property(pgff_fuzzers GLOBAL PROPERTY PGFF_FUZZERS)
add_custom_target(fuzzers DEPENDS ${pgff_fuzzers})

# The generated seeds (scripts/fuzz.sh runs it into build-fuzz/corpus/).
add_executable(fuzz_make_seeds make_seeds_main.cc make_seeds.cc)
target_compile_options(fuzz_make_seeds PRIVATE ${PGFF_FUZZ_FLAGS})
target_link_options(fuzz_make_seeds PRIVATE ${PGFF_FUZZ_FLAGS})
target_link_libraries(fuzz_make_seeds PRIVATE pgff_fuzz_readers)
add_dependencies(fuzzers fuzz_make_seeds)

# fuzz_all: every harness and the seed generator in one binary, linked once (scripts/fuzz.sh --smoke, CI's
# run). Each harness source is compiled through a generated wrapper that renames its LLVMFuzzerTestOneInput;
# all_fuzzer.cc picks the one named by the symlink it is called through, fuzz/all/fuzz_<name>.
get_property(pgff_fuzz_names GLOBAL PROPERTY PGFF_FUZZ_NAMES)
set(all_dir ${CMAKE_CURRENT_BINARY_DIR}/all)
set(all_sources all_fuzzer.cc make_seeds.cc ${all_dir}/harness_table.cc)
set(all_declarations "")
set(all_rows "")
foreach(name ${pgff_fuzz_names})
  set(entry "#define LLVMFuzzerTestOneInput PgffFuzz_${name}\n"
            "#include \"${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzzer.cc\"\n#undef LLVMFuzzerTestOneInput\n")
  string(CONCAT entry ${entry})
  file(CONFIGURE OUTPUT ${all_dir}/${name}_entry.cc CONTENT "${entry}" @ONLY)
  list(APPEND all_sources ${all_dir}/${name}_entry.cc)
  string(APPEND all_declarations "extern \"C\" int PgffFuzz_${name}(const std::uint8_t*, std::size_t);\n")
  string(APPEND all_rows "      {\"${name}\", &PgffFuzz_${name}},\n")
endforeach()
file(CONFIGURE OUTPUT ${all_dir}/harness_table.cc CONTENT "#include \"all_harnesses.h\"
${all_declarations}
std::span<const pgff::fuzz::Harness> pgff::fuzz::AllHarnesses() {
  static constexpr Harness kHarnesses[] = {
${all_rows}  };
  return kHarnesses;
}
" @ONLY)
add_executable(fuzz_all ${all_sources})
set_target_properties(fuzz_all PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${all_dir})
target_compile_options(fuzz_all PRIVATE -fsanitize=fuzzer ${PGFF_FUZZ_FLAGS})
target_link_options(fuzz_all PRIVATE -fsanitize=fuzzer ${PGFF_FUZZ_FLAGS})
target_link_libraries(fuzz_all PRIVATE pgff_fuzz_config pgff_fuzz_readers)
pgff_set_warnings(fuzz_all)
pgff_fuzz_unity(fuzz_all)
foreach(name ${pgff_fuzz_names} make_seeds)
  add_custom_command(TARGET fuzz_all POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E create_symlink fuzz_all ${all_dir}/fuzz_${name} VERBATIM)
endforeach()

# Sequence readers (and writers of the formats pgff exports) behind one SequenceSource interface.
# Logs: ROS 2 sqlite3 bags, chunk compression of ROS 1 bags (bz2, lz4) and MCAP (lz4, zstd).
find_package(SQLite3 REQUIRED)
find_package(BZip2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

pgff_add_module(NAME loaders
  SOURCES src/open_sequence.cc src/inspect.cc src/inspect_report.cc
          src/common/binary_io.cc src/common/file_list.cc src/common/frame_range.cc src/common/partial_read.cc
          src/common/point_time.cc src/common/streams.cc
          src/kitti/kitti_bin.cc src/kitti/kitti_calib.cc src/kitti/kitti_export.cc
          src/kitti/kitti_odometry_source.cc src/kitti/kitti_raw.cc src/kitti/kitti_raw_source.cc
          src/nclt/nclt_decode.cc src/nclt/nclt_export.cc src/nclt/nclt_source.cc src/nclt/nclt_streams.cc
          src/sim/sim_format.cc src/sim/sim_source.cc src/sim/sim_writer.cc
          src/cloud_folder/cloud_file.cc src/cloud_folder/pcd_file.cc src/cloud_folder/point_cloud_folder_source.cc
          src/bag/decompress.cc src/packets/pcap_reader.cc
          src/bag/log_reader.cc src/msgs/decode.cc src/msgs/tf_encode.cc src/packets/pcap_sensor.cc
          src/frames/frame_assembler.cc src/logs/log_streams.cc src/logs/log_topics_report.cc src/logs/log_source.cc
          src/logs/lidar_messages.cc src/logs/lidar_packets.cc src/logs/log_trajectory.cc src/logs/log_export.cc
          src/bag/crc32.cc src/bag/mcap_records.cc src/bag/mcap_scan.cc src/bag/mcap_summary.cc src/bag/mcap_reader.cc src/bag/mcap_writer.cc src/bag/sqlite_db.cc src/bag/ros2_sqlite_reader.cc src/msgs/cdr_stream.cc src/msgs/cdr.cc src/msgs/cdr_definitions.cc
          src/packets/velodyne_calibration.cc src/packets/velodyne_calibration_io.cc src/packets/velodyne_packet.cc
          src/packets/velodyne_geometry.cc src/packets/velodyne_decoder.cc src/packets/velodyne_decoder_output.cc src/packets/velodyne_pcap_source.cc src/packets/pcap_frames.cc
          src/packets/ouster_metadata.cc src/packets/ouster_packet.cc src/packets/ouster_decoder.cc src/packets/ouster_pcap_source.cc
          src/logs/pointcloud2_layout.cc src/logs/pointcloud2_scan.cc src/logs/sweep_assembler.cc
          src/logs/azimuth.cc
          src/packets/velodyne_nebula.cc src/packets/velodyne_nebula_vlp32.cc src/packets/velodyne_nebula_sweep.cc
          src/bag/rosbag1_records.cc src/bag/rosbag1_file.cc src/bag/rosbag1_reader.cc src/bag/rosbag1_index.cc
          src/bag/rosbag1_writer.cc src/msgs/ros1_serialization.cc src/msgs/ros1_encode.cc
          src/sim/sim_truth_json.cc  # issue 19: the manifest's platform_errors block
  DEPS pgff::common pgff::eval pgff::lie pgff::sim pgff::pipeline pgff::results nlohmann_json::nlohmann_json
  PRIVATE_DEPS SQLite::SQLite3 yaml-cpp BZip2::BZip2 PkgConfig::ZSTD PkgConfig::LZ4)
# Private headers are named from src/, by format folder: "common/streams.h", "nclt/nclt_streams.h".
target_include_directories(pgff_loaders PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# --- issue 19: `pgff inspect --stats` (scan statistics over a sequence; appended by its author) ---
target_sources(pgff_loaders PRIVATE src/inspect_stats.cc src/inspect_stats_report.cc)
# --- issue 19 (wip/lidarerr): the manifest's lidar_errors block ---
target_sources(pgff_loaders PRIVATE src/sim/sim_lidar_errors.cc)

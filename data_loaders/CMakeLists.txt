# Sequence readers (and writers of the formats pgff exports) behind one SequenceSource interface.
find_package(Open3D REQUIRED)

pgff_add_module(NAME loaders
  SOURCES src/binary_io.cc src/cloud_file.cc src/csv.cc src/file_list.cc src/frame_range.cc src/inspect.cc
          src/inspect_report.cc src/kitti_bin.cc src/kitti_export.cc src/kitti_odometry_source.cc src/kitti_raw.cc
          src/kitti_raw_source.cc src/nclt_decode.cc src/nclt_export.cc src/nclt_source.cc src/nclt_streams.cc
          src/open_sequence.cc src/partial_read.cc src/point_cloud_folder_source.cc src/point_time.cc
          src/sim_format.cc src/sim_source.cc src/sim_writer.cc src/streams.cc src/text_table.cc
  DEPS pgff::common pgff::eval pgff::lie pgff::sim nlohmann_json::nlohmann_json
  PRIVATE_DEPS Open3D::Open3D)

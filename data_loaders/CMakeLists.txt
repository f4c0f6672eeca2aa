# Sequence readers (and writers of the formats pgff exports) behind one SequenceSource interface.
pgff_add_module(NAME loaders
  SOURCES src/csv.cc src/kitti_export.cc src/sim_format.cc src/sim_source.cc src/sim_writer.cc
  DEPS pgff::common pgff::eval pgff::sim nlohmann_json::nlohmann_json)
target_include_directories(pgff_loaders PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

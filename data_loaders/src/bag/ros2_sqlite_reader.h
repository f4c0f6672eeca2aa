// LogReader over a ROS 2 bag in sqlite3 storage (rosbag2_storage_default_plugins): a folder with
// metadata.yaml and the .db3 files it lists (relative_file_paths, read in that order), or a bare .db3.
// Each .db3 holds topics(id, name, type, serialization_format, offered_qos_profiles) and
// messages(id, topic_id, timestamp, data); messages are streamed ORDER BY timestamp, id with one prepared
// statement per file (never all in memory). Message counts come from metadata.yaml
// (topics_with_message_count) or, without it, from a COUNT query.
#pragma once

#include <filesystem>
#include <memory>

#include "bag/log_reader.h"

namespace pgff::loaders {

/// Throws InputError naming the file for a folder without .db3 files, a storage other than sqlite3, a
/// compressed bag, missing tables, a serialization format other than cdr, or a corrupt database; Next()
/// throws naming the file and the message id for a message whose topic_id is unknown.
std::unique_ptr<LogReader> OpenRos2Sqlite(const std::filesystem::path& path);

}  // namespace pgff::loaders

// LogReader over an MCAP file (mcap.dev/spec): topics from the summary section (schemas, channels,
// statistics for the message counts, chunk indexes to pass over chunks without selected topics), messages
// in file order chunk by chunk. Without a summary, or when the file is truncated (no footer), the topics
// come from a scan of the whole file first and a warning says so; a truncated file then yields the messages
// before the cut and throws InputError naming the byte offset of the cut record.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>

#include "bag/log_reader.h"

namespace pgff::loaders {

struct McapReaderOptions {
  /// A chunk whose uncompressed size exceeds this is rejected before allocating (rosbag2 writes 4-8 MiB).
  std::uint64_t max_chunk_bytes = std::uint64_t{1} << 30;
};

/// Channels with message_encoding "cdr" are read as Serialization::kCdr, "ros1" as kRos1; channels of
/// other encodings (json, protobuf, ...) are left out of Topics() with a warning.
std::unique_ptr<LogReader> OpenMcap(const std::filesystem::path& path, McapReaderOptions options = {});

}  // namespace pgff::loaders

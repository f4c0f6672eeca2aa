// The index side of the MCAP reader: the footer and the summary section, or, when they are absent, the
// same facts collected by scanning the data section.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bag/mcap_records.h"
#include "bag/mcap_scan.h"

namespace pgff::loaders::mcap {

struct FileIndex {
  std::map<std::uint16_t, Schema> schemas;
  std::vector<Channel> channels;                          ///< in the order they appear
  std::map<std::uint16_t, std::uint64_t> message_counts;  ///< per channel, when known
  bool counts_known = false;
  /// Per chunk (by file offset): the channels with messages in it (from the chunk indexes).
  std::map<std::uint64_t, std::vector<std::uint16_t>> chunk_channels;
  std::uint64_t data_end = 0;  ///< the data section ends here (summary start or end of file)
  std::vector<std::string> warnings;
};

/// Reads the leading magic and the header record; returns the offset of the first data record.
std::uint64_t ReadStart(McapFile& file, Header& header);

/// The summary of a file that has a footer with a summary; nullopt (with the reason in `why_not`) when the
/// file has no footer (truncated) or its footer says there is no summary. A summary that is there but
/// corrupt (CRC mismatch, bad record) throws InputError.
std::optional<FileIndex> ReadSummary(McapFile& file, std::uint64_t data_start, std::string& why_not);

/// The index collected by walking the data section (decompressing every chunk); stops with a warning at a
/// truncated or corrupt record.
FileIndex ScanIndex(McapFile& file, std::uint64_t data_start, std::uint64_t max_chunk_bytes);

}  // namespace pgff::loaders::mcap

// The topic table of `pgff inspect LOG`: every topic of a log whatever its message type (for a pcap: every
// UDP port and datagram size), with type, count, rate, time span, gaps, out-of-order and duplicated
// messages, from the log's record stamps (no message is decoded, so it works for types pgff does not know).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/time.h"

namespace pgff::loaders {

struct TopicStats {
  std::string name;
  std::string type;
  std::string serialization;                 ///< "ros1" or "cdr"
  std::optional<std::size_t> indexed_count;  ///< what the log's index / summary / database says
  std::size_t messages = 0;
  std::uint64_t bytes = 0;
  TimeNs first_ns = 0, last_ns = 0;
  double rate_hz = 0.0;  ///< 1 / median spacing of the record stamps
  std::size_t gaps = 0;  ///< spacings above 2 x the median (messages missing)
  double longest_gap_s = 0.0;
  std::size_t out_of_order = 0;  ///< record stamp earlier than the previous message's of the topic
  std::size_t duplicated = 0;    ///< same stamp and same bytes as the previous message of the topic
};

struct LogTopicsReport {
  std::string format;  ///< LogReader::FormatName()
  std::string path;
  std::size_t messages = 0;
  std::uint64_t bytes = 0;
  TimeNs first_ns = 0, last_ns = 0;
  std::vector<TopicStats> topics;
  std::vector<std::string> warnings;
  std::string stopped;  ///< the error that ended the reading (topics before it are counted)
};

/// True when `path` is a log (ROS 1 bag, ROS 2 bag folder or .db3, MCAP file) or a pcap (whose streams
/// are its UDP destination ports).
bool IsLog(const std::filesystem::path& path);

/// Reads every message of the log once (on_message(messages done) after each, for progress). A bad
/// record ends the reading: the report holds what came before and the error in `stopped`.
LogTopicsReport InspectLogTopics(const std::filesystem::path& log,
                                 const std::function<void(std::size_t)>& on_message = {});

std::string FormatLogTopicsText(const LogTopicsReport& report);
nlohmann::json LogTopicsToJson(const LogTopicsReport& report);

}  // namespace pgff::loaders

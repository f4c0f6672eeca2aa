// Per-topic statistics of a log (log_topics_report.h).
#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <string_view>

#include "bag/log_reader.h"
#include "packets/pcap_reader.h"
#include "packets/pcap_sensor.h"
#include "pgff/common/error.h"
#include "pgff/loaders/inspect_log.h"

namespace pgff::loaders {

namespace {

// Per-topic accumulation: spacings kept to take their median (a log has at most millions of messages, and
// 8 bytes each is the price of an exact median).
struct Accumulator {
  std::vector<TimeNs> spacings;
  std::size_t previous_hash = 0;
  TimeNs previous_ns = std::numeric_limits<TimeNs>::min();
};

std::size_t HashBytes(const std::vector<std::uint8_t>& data) {
  return std::hash<std::string_view>{}(
      std::string_view(reinterpret_cast<const char*>(data.data()), data.size()));
}

void Add(TopicStats& stats, Accumulator& acc, const LogMessage& message) {
  const std::size_t hash = HashBytes(message.data);
  if (stats.messages == 0) {
    stats.first_ns = message.log_stamp_ns;
  } else {
    if (message.log_stamp_ns < acc.previous_ns) ++stats.out_of_order;
    if (message.log_stamp_ns == acc.previous_ns && hash == acc.previous_hash) ++stats.duplicated;
    acc.spacings.push_back(message.log_stamp_ns - acc.previous_ns);
  }
  stats.last_ns = std::max(stats.last_ns, message.log_stamp_ns);
  ++stats.messages;
  stats.bytes += message.data.size();
  acc.previous_ns = message.log_stamp_ns;
  acc.previous_hash = hash;
}

void Finish(TopicStats& stats, Accumulator& acc) {
  if (acc.spacings.empty()) return;
  std::vector<TimeNs> sorted = acc.spacings;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const TimeNs median = sorted[sorted.size() / 2];
  if (median <= 0) return;
  stats.rate_hz = 1e9 / static_cast<double>(median);
  for (TimeNs spacing : acc.spacings) {
    if (spacing > 2 * median) {
      ++stats.gaps;
      stats.longest_gap_s = std::max(stats.longest_gap_s, NsToSeconds(spacing));
    }
  }
}

void AddWarnings(LogTopicsReport& report) {
  for (const TopicStats& stats : report.topics) {
    if (stats.messages == 0) report.warnings.push_back(fmt::format("{}: no messages", stats.name));
    if (stats.out_of_order > 0) {
      report.warnings.push_back(
          fmt::format("{}: {} messages recorded out of order (stamp before the previous one)", stats.name,
                      stats.out_of_order));
    }
    if (stats.duplicated > 0) {
      report.warnings.push_back(
          fmt::format("{}: {} duplicated messages (same stamp and content)", stats.name, stats.duplicated));
    }
    if (stats.indexed_count && *stats.indexed_count != stats.messages && report.stopped.empty()) {
      report.warnings.push_back(fmt::format("{}: the log's index says {} messages, {} were read", stats.name,
                                            *stats.indexed_count, stats.messages));
    }
  }
}

// One message into the log-wide totals and its topic's statistics.
void Record(LogTopicsReport& report, std::size_t topic, std::vector<Accumulator>& accumulators,
            const LogMessage& message, const std::function<void(std::size_t)>& on_message) {
  if (report.messages == 0) report.first_ns = message.log_stamp_ns;
  report.first_ns = std::min(report.first_ns, message.log_stamp_ns);
  report.last_ns = std::max(report.last_ns, message.log_stamp_ns);
  ++report.messages;
  report.bytes += message.data.size();
  Add(report.topics[topic], accumulators[topic], message);
  if (on_message) on_message(report.messages);
}

// Rates and gaps from the spacings, then the reader's and the statistics' warnings.
void Conclude(LogTopicsReport& report, std::vector<Accumulator>& accumulators,
              std::vector<std::string> warnings) {
  for (std::size_t i = 0; i < report.topics.size(); ++i) Finish(report.topics[i], accumulators[i]);
  report.warnings = std::move(warnings);
  AddWarnings(report);
}

}  // namespace

bool IsLog(const std::filesystem::path& path) {
  std::error_code ec;
  return !DetectLogFormat(path).empty() || (std::filesystem::is_regular_file(path, ec) && IsPcapFile(path));
}

namespace {

// A pcap's streams are its UDP destination ports (one "topic" per port and datagram size).
LogTopicsReport InspectPcapPorts(const std::filesystem::path& pcap,
                                 const std::function<void(std::size_t)>& on_message) {
  PcapReader reader(pcap);
  LogTopicsReport report;
  report.format = "pcap (UDP datagrams by destination port)";
  report.path = pcap.string();
  std::map<std::pair<std::uint16_t, std::size_t>, std::size_t> index;  // (port, size) -> topic
  std::vector<Accumulator> accumulators;
  try {
    while (std::optional<UdpDatagram> d = reader.Next()) {
      const auto key = std::make_pair(d->dst_port, d->payload.size());
      auto [it, added] = index.emplace(key, report.topics.size());
      if (added) {
        TopicStats stats;
        stats.name = fmt::format("udp:{}", d->dst_port);
        stats.type = fmt::format("{}-byte datagrams", d->payload.size());
        stats.serialization = "raw";
        report.topics.push_back(stats);
        accumulators.emplace_back();
      }
      LogMessage message;
      message.log_stamp_ns = d->stamp_ns;
      message.data = std::move(d->payload);
      Record(report, it->second, accumulators, message, on_message);
    }
  } catch (const InputError& error) {
    report.stopped = error.what();
  }
  std::vector<std::string> warnings = reader.Warnings();
  if (reader.NonUdpPackets() > 0) {
    warnings.push_back(
        fmt::format("{} packets that are not UDP over IPv4 passed over", reader.NonUdpPackets()));
  }
  Conclude(report, accumulators, std::move(warnings));
  return report;
}

}  // namespace

LogTopicsReport InspectLogTopics(const std::filesystem::path& log,
                                 const std::function<void(std::size_t)>& on_message) {
  if (DetectLogFormat(log).empty() && IsPcapFile(log)) return InspectPcapPorts(log, on_message);
  const std::unique_ptr<LogReader> opened = OpenLogReader(log);
  LogReader& reader = *opened;
  LogTopicsReport report;
  report.format = reader.FormatName();
  report.path = reader.Path().string();
  for (const LogTopic& topic : reader.Topics()) {
    TopicStats stats;
    stats.name = topic.name;
    stats.type = topic.type;
    stats.serialization = topic.serialization == Serialization::kCdr ? "cdr" : "ros1";
    stats.indexed_count = topic.message_count;
    report.topics.push_back(stats);
  }
  std::vector<Accumulator> accumulators(report.topics.size());
  try {
    while (std::optional<LogMessage> message = reader.Next()) {
      if (message->topic >= report.topics.size()) continue;  // the reader guarantees it; defensive
      Record(report, message->topic, accumulators, *message, on_message);
    }
  } catch (const InputError& error) {
    report.stopped = error.what();
  }
  Conclude(report, accumulators, reader.Warnings());
  return report;
}

std::string FormatLogTopicsText(const LogTopicsReport& report) {
  std::string text = fmt::format("log: {} ({})\n", report.path, report.format);
  text += fmt::format("messages: {} ({:.1f} MB) over {:.3f} s\n", report.messages, report.bytes / 1e6,
                      NsToSeconds(report.last_ns - report.first_ns));
  text += fmt::format("topics: {}\n", report.topics.size());
  for (const TopicStats& t : report.topics) {
    text += fmt::format("  {}  {}  {} msgs  {:.2f} Hz  {:.3f} s", t.name, t.type, t.messages, t.rate_hz,
                        NsToSeconds(t.last_ns - t.first_ns));
    if (t.gaps > 0) text += fmt::format("  {} gaps (longest {:.3f} s)", t.gaps, t.longest_gap_s);
    text += "\n";
  }
  return text;
}

nlohmann::json LogTopicsToJson(const LogTopicsReport& report) {
  nlohmann::json topics = nlohmann::json::array();
  for (const TopicStats& t : report.topics) {
    topics.push_back({{"name", t.name},
                      {"type", t.type},
                      {"messages", t.messages},
                      {"bytes", t.bytes},
                      {"first_stamp_s", NsToSeconds(t.first_ns)},
                      {"last_stamp_s", NsToSeconds(t.last_ns)},
                      {"rate_hz", t.rate_hz},
                      {"gaps", t.gaps},
                      {"longest_gap_s", t.longest_gap_s},
                      {"out_of_order", t.out_of_order},
                      {"duplicated", t.duplicated},
                      {"serialization", t.serialization}});
  }
  return {{"format", report.format},
          {"path", report.path},
          {"messages", report.messages},
          {"bytes", report.bytes},
          {"duration_s", NsToSeconds(report.last_ns - report.first_ns)},
          {"topics", topics},
          {"warnings", report.warnings},
          {"stopped", report.stopped}};
}

}  // namespace pgff::loaders

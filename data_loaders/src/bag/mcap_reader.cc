#include "bag/mcap_reader.h"

#include <fmt/format.h>

#include <unordered_map>

#include "bag/mcap_summary.h"
#include "pgff/common/error.h"

namespace pgff::loaders {
namespace {

using mcap::Opcode;

class McapReader final : public LogReader {
 public:
  McapReader(const std::filesystem::path& path, McapReaderOptions options);

  const std::filesystem::path& Path() const override { return path_; }
  std::string FormatName() const override { return "MCAP"; }
  const std::vector<LogTopic>& Topics() const override { return topics_; }
  void SelectTopics(const std::vector<std::size_t>& topics) override;
  std::optional<LogMessage> Next() override;
  std::vector<std::string> Warnings() const override { return warnings_; }

 private:
  void BuildTopics(const mcap::FileIndex& index);
  bool SkipChunk(std::uint64_t chunk_offset) const;

  std::filesystem::path path_;
  McapReaderOptions options_;
  mcap::McapFile file_;
  std::vector<LogTopic> topics_;
  std::vector<std::string> warnings_;
  std::unordered_map<std::uint16_t, std::size_t> topic_of_channel_;
  std::unordered_map<std::uint16_t, bool> channel_unsupported_;
  std::vector<bool> selected_;
  std::map<std::uint64_t, std::vector<std::uint16_t>> chunk_channels_;
  std::unique_ptr<mcap::DataWalker> walker_;
  std::size_t next_index_ = 0;
};

McapReader::McapReader(const std::filesystem::path& path, McapReaderOptions options)
    : path_(path), options_(options), file_(path) {
  mcap::Header header;
  const std::uint64_t data_start = mcap::ReadStart(file_, header);
  std::string why_not;
  std::optional<mcap::FileIndex> index = mcap::ReadSummary(file_, data_start, why_not);
  if (!index) {
    warnings_.push_back(
        fmt::format("{}: no summary section because {}; topics and counts come from a scan of "
                    "the whole file",
                    path_.string(), why_not));
    index = mcap::ScanIndex(file_, data_start, options_.max_chunk_bytes);
  }
  warnings_.insert(warnings_.end(), index->warnings.begin(), index->warnings.end());
  BuildTopics(*index);
  chunk_channels_ = std::move(index->chunk_channels);
  selected_.assign(topics_.size(), true);
  mcap::WalkOptions walk{data_start, index->data_end, options_.max_chunk_bytes,
                         [this](std::uint64_t offset) { return SkipChunk(offset); }};
  walker_ = std::make_unique<mcap::DataWalker>(file_, std::move(walk));
}

void McapReader::BuildTopics(const mcap::FileIndex& index) {
  for (const mcap::Channel& channel : index.channels) {
    LogTopic topic;
    topic.name = channel.topic;
    if (channel.message_encoding == "cdr") {
      topic.serialization = Serialization::kCdr;
    } else if (channel.message_encoding == "ros1") {
      topic.serialization = Serialization::kRos1;
    } else {
      warnings_.push_back(
          fmt::format("{}: channel {} ({}) has message encoding \"{}\" (not cdr or ros1); its "
                      "messages are passed over",
                      path_.string(), channel.id, channel.topic, channel.message_encoding));
      channel_unsupported_[channel.id] = true;
      continue;
    }
    if (const auto schema = index.schemas.find(channel.schema_id); schema != index.schemas.end()) {
      topic.type = schema->second.name;
      topic.definition.assign(schema->second.data.begin(), schema->second.data.end());
    }
    if (index.counts_known) {
      const auto count = index.message_counts.find(channel.id);
      topic.message_count = count == index.message_counts.end() ? 0 : count->second;
    }
    topic_of_channel_[channel.id] = topics_.size();
    topics_.push_back(std::move(topic));
  }
}

void McapReader::SelectTopics(const std::vector<std::size_t>& topics) {
  selected_.assign(topics_.size(), false);
  for (const std::size_t topic : topics) {
    PGFF_CHECK(topic < topics_.size(), "topic {} of {}", topic, topics_.size());
    selected_[topic] = true;
  }
}

bool McapReader::SkipChunk(std::uint64_t chunk_offset) const {
  const auto chunk = chunk_channels_.find(chunk_offset);
  if (chunk == chunk_channels_.end()) return false;
  for (const std::uint16_t channel : chunk->second) {
    const auto topic = topic_of_channel_.find(channel);
    if (topic != topic_of_channel_.end() && selected_[topic->second]) return false;
  }
  return true;
}

std::optional<LogMessage> McapReader::Next() {
  mcap::RecordView record;
  while (walker_->Next(record)) {
    if (record.opcode != Opcode::kMessage) continue;  // schemas and channels are known from the index
    const std::string where = record.in_chunk
                                  ? fmt::format("{}: chunk at byte {}, message at byte {} of its records",
                                                path_.string(), record.file_offset, record.offset_in_chunk)
                                  : fmt::format("{}: message at byte {}", path_.string(), record.file_offset);
    ByteCursor cursor(record.content, where);
    const mcap::MessageHeader header = mcap::ParseMessageHeader(cursor);
    const auto topic = topic_of_channel_.find(header.channel_id);
    if (topic == topic_of_channel_.end()) {
      if (channel_unsupported_.count(header.channel_id)) continue;
      throw InputError(
          fmt::format("{}: channel id {} was not defined by a channel record", where, header.channel_id));
    }
    if (!selected_[topic->second]) continue;
    if (header.log_time_ns > static_cast<std::uint64_t>(INT64_MAX))
      throw InputError(fmt::format("{}: log time {} ns does not fit int64", where, header.log_time_ns));
    const ByteSpan data = cursor.Take(cursor.Remaining(), "message.data");
    LogMessage message;
    message.topic = topic->second;
    message.log_stamp_ns = static_cast<TimeNs>(header.log_time_ns);
    message.data.assign(data.begin(), data.end());
    message.index = next_index_++;
    message.file_offset = record.file_offset;
    return message;
  }
  return std::nullopt;
}

}  // namespace

std::unique_ptr<LogReader> OpenMcap(const std::filesystem::path& path, McapReaderOptions options) {
  return std::make_unique<McapReader>(path, options);
}

}  // namespace pgff::loaders

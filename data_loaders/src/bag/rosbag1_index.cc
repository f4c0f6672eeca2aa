// The Rosbag1Reader's topics: connection records (checked against the md5sums of the types pgff decodes)
// and message counts, from the index at index_pos or by scanning a bag without one.
#include <fmt/format.h>

#include "bag/rosbag1_reader.h"
#include "msgs/ros1_serialization.h"
#include "pgff/common/error.h"

namespace pgff::loaders {
namespace {

using rosbag1::Op;
using CountByConnection = std::unordered_map<std::uint32_t, std::size_t>;

// Chunk info data (spec, "Chunk info"): `count` pairs of uint32 connection id, uint32 message count.
void AddChunkInfoCounts(const rosbag1::RecordHeader& header, ByteSpan data, CountByConnection& counts) {
  const std::uint32_t version = header.RequiredU32("ver");
  if (version != 1) throw InputError(fmt::format("{}: version {}, expected 1", header.What(), version));
  const std::uint32_t connections = header.RequiredU32("count");
  if (data.size() != std::uint64_t{connections} * 8)
    throw InputError(fmt::format("{}: {} connections need {} bytes of data, the record has {}", header.What(),
                                 connections, std::uint64_t{connections} * 8, data.size()));
  ByteCursor cursor(data, header.What());
  for (std::uint32_t i = 0; i < connections; ++i) {
    const auto connection = cursor.Read<std::uint32_t>("connection id");
    counts[connection] += cursor.Read<std::uint32_t>("message count");
  }
}

}  // namespace

void Rosbag1Reader::RegisterConnection(const rosbag1::RecordHeader& header, ByteSpan data) {
  const std::uint32_t connection = header.RequiredU32("conn");
  const std::string topic_name = header.RequiredString("topic");
  if (const auto known = topic_of_connection_.find(connection); known != topic_of_connection_.end()) {
    if (topics_[known->second].name != topic_name)
      throw InputError(fmt::format("{}: connection {} was defined before for topic '{}', now for '{}'",
                                   header.What(), connection, topics_[known->second].name, topic_name));
    return;
  }
  const rosbag1::FieldList fields(data, header.What() + " data");
  LogTopic topic;
  topic.name = topic_name;
  topic.type = fields.RequiredString("type");
  topic.md5sum = fields.RequiredString("md5sum");
  topic.definition = fields.RequiredString("message_definition");
  topic.serialization = Serialization::kRos1;
  if (topic.type.empty())
    throw InputError(fmt::format("{}: topic '{}' has an empty type (expected e.g. sensor_msgs/PointCloud2)",
                                 header.What(), topic.name));
  const std::string known_md5 = msgs::ros1::KnownMd5(topic.type);
  if (!known_md5.empty() && topic.md5sum != known_md5)
    throw InputError(
        fmt::format("{}: topic '{}' of type {} has md5sum {}, expected {} (another version of "
                    "the message that pgff cannot decode)",
                    header.What(), topic.name, topic.type, topic.md5sum, known_md5));
  std::size_t index = 0;
  while (index < topics_.size() && (topics_[index].name != topic.name || topics_[index].type != topic.type))
    ++index;
  if (index == topics_.size()) topics_.push_back(std::move(topic));
  topic_of_connection_.emplace(connection, index);
}

bool Rosbag1Reader::ReadIndex() {
  const std::string& name = file_.Name();
  if (header_.index_pos == 0) {
    warnings_.push_back(
        fmt::format("{}: the bag header has no index (index_pos 0: the bag was not closed); "
                    "read by scanning all records",
                    name));
    return false;
  }
  if (header_.index_pos < first_record_ || header_.index_pos >= file_.Size()) {
    warnings_.push_back(
        fmt::format("{}: the index position {} is outside the file of {} bytes (bag cut "
                    "short?); read by scanning all records",
                    name, header_.index_pos, file_.Size()));
    return false;
  }
  CountByConnection counts;
  std::size_t chunk_infos = 0;
  try {
    for (auto record = file_.ReadRecord(header_.index_pos); record;
         record = file_.ReadRecord(record->End())) {
      const rosbag1::RecordHeader header(record->header_bytes, name,
                                         fmt::format("at byte {}", record->offset));
      if (header.Op() == static_cast<std::uint8_t>(Op::kConnection)) {
        file_.ReadData(*record, read_buffer_);
        RegisterConnection(header, read_buffer_);
      } else if (header.Op() == static_cast<std::uint8_t>(Op::kChunkInfo)) {
        file_.ReadData(*record, read_buffer_);
        AddChunkInfoCounts(header, read_buffer_, counts);
        ++chunk_infos;
      }
    }
  } catch (const rosbag1::TruncatedBag& error) {
    warnings_.push_back(fmt::format("{}; the index is unusable, read by scanning all records", error.what()));
    topics_.clear();
    topic_of_connection_.clear();
    return false;
  }
  if (topic_of_connection_.size() != header_.conn_count || chunk_infos != header_.chunk_count)
    warnings_.push_back(
        fmt::format("{}: the index holds {} connections and {} chunk infos, the bag header "
                    "says {} and {}",
                    name, topic_of_connection_.size(), chunk_infos, header_.conn_count, header_.chunk_count));
  if (chunk_infos > 0) {
    for (LogTopic& topic : topics_) topic.message_count = 0;
    for (const auto& [connection, topic] : topic_of_connection_)
      *topics_[topic].message_count += counts[connection];
  }
  data_end_ = header_.index_pos;
  return true;
}

void Rosbag1Reader::ScanForConnections() {
  data_end_ = file_.Size();
  Rewind();
  CountByConnection counts;
  try {
    Advance(false, &counts);
  } catch (const rosbag1::TruncatedBag&) {
    return;  // Next() reports the cut where it is, after the messages before it
  }
  for (LogTopic& topic : topics_) topic.message_count = 0;
  for (const auto& [connection, topic] : topic_of_connection_)
    *topics_[topic].message_count += counts[connection];
}

}  // namespace pgff::loaders

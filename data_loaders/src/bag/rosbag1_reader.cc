#include "bag/rosbag1_reader.h"

#include <fmt/format.h>

#include "pgff/common/error.h"

namespace pgff::loaders {
namespace {

using rosbag1::Op;

// rosbag's chunks default to 768 KiB and hold at least one whole message; 1 GiB bounds what a corrupt
// size field can make the reader allocate while leaving room for any real sensor message.
constexpr std::uint32_t kMaxChunkBytes = 1u << 30;

Compression ParseChunkCompression(const rosbag1::RecordHeader& header) {
  const std::string name = header.RequiredString("compression");
  if (name == "none") return Compression::kNone;
  if (name == "bz2") return Compression::kBz2;
  if (name == "lz4") return Compression::kLz4;
  throw InputError(
      fmt::format("{}: unknown compression '{}' (expected none, bz2 or lz4)", header.What(), name));
}

}  // namespace

Rosbag1Reader::Rosbag1Reader(std::filesystem::path path) : path_(std::move(path)), file_(path_) {
  ReadBagHeader();
  if (!ReadIndex()) ScanForConnections();
  Rewind();
}

void Rosbag1Reader::ReadBagHeader() {
  const std::uint64_t offset = rosbag1::kMagic.size();
  const auto record = file_.ReadRecord(offset);
  if (!record)
    throw InputError(fmt::format("{}: bag header at byte {}: expected a bag header record, the file ends",
                                 file_.Name(), offset));
  const rosbag1::RecordHeader header(record->header_bytes, file_.Name(), fmt::format("at byte {}", offset));
  if (header.Op() != static_cast<std::uint8_t>(Op::kBagHeader))
    throw InputError(fmt::format("{}: expected the bag header record (op 0x03) first", header.What()));
  header_.index_pos = header.RequiredU64("index_pos");
  header_.conn_count = header.RequiredU32("conn_count");
  header_.chunk_count = header.RequiredU32("chunk_count");
  first_record_ = record->End();
}

void Rosbag1Reader::SelectTopics(const std::vector<std::size_t>& topics) {
  select_all_ = false;
  selected_.assign(topics_.size(), false);
  for (const std::size_t topic : topics) {
    PGFF_CHECK(topic < topics_.size(), "topic index {} of {} topics", topic, topics_.size());
    selected_[topic] = true;
  }
}

std::optional<LogMessage> Rosbag1Reader::Next() {
  if (failure_) throw InputError(*failure_);
  try {
    return Advance(true, nullptr);
  } catch (const InputError& error) {
    failure_ = error.what();
    throw;
  }
}

void Rosbag1Reader::Rewind() {
  next_record_ = first_record_;
  chunk_ = Chunk{};
  message_index_ = 0;
}

std::optional<LogMessage> Rosbag1Reader::Advance(bool deliver,
                                                 std::unordered_map<std::uint32_t, std::size_t>* counts) {
  while (true) {
    if (chunk_.position < chunk_.bytes.size()) {
      if (auto message = NextInChunk(deliver, counts)) return message;
      continue;
    }
    if (next_record_ >= data_end_) return std::nullopt;
    const auto record = file_.ReadRecord(next_record_);
    if (!record) return std::nullopt;
    const rosbag1::RecordHeader header(record->header_bytes, file_.Name(),
                                       fmt::format("at byte {}", record->offset));
    next_record_ = record->End();
    switch (static_cast<Op>(header.Op())) {
      case Op::kChunk:
        LoadChunk(*record, header);
        break;
      case Op::kConnection:
        file_.ReadData(*record, read_buffer_);
        RegisterConnection(header, read_buffer_);
        break;
      case Op::kMessageData:
        throw InputError(
            fmt::format("{}: expected inside a chunk (bag v2.0 stores messages in chunks)", header.What()));
      case Op::kBagHeader:
        throw InputError(fmt::format("{}: a second bag header (expected one, at byte 13)", header.What()));
      default:  // index data and chunk info: the index was read up front
        break;
    }
  }
}

void Rosbag1Reader::LoadChunk(const rosbag1::FileRecord& record, const rosbag1::RecordHeader& header) {
  const Compression compression = ParseChunkCompression(header);
  const std::uint32_t size = header.RequiredU32("size");
  if (size > kMaxChunkBytes)
    throw InputError(fmt::format("{}: uncompressed size {} bytes is over the limit of {} bytes",
                                 header.What(), size, kMaxChunkBytes));
  chunk_ = Chunk{};
  chunk_.record_offset = record.offset;
  if (compression == Compression::kNone) {
    if (record.data_size != size)
      throw InputError(fmt::format("{}: uncompressed chunk has {} bytes of data, its header says {}",
                                   header.What(), record.data_size, size));
    file_.ReadData(record, chunk_.bytes);
    chunk_.data_offset = record.data_offset;
  } else {
    file_.ReadData(record, read_buffer_);
    chunk_.bytes = Decompress(compression, read_buffer_, size, header.What());
  }
}

std::string Rosbag1Reader::LocationInChunk(std::size_t position) const {
  if (chunk_.data_offset) return fmt::format("at byte {}", *chunk_.data_offset + position);
  return fmt::format("at byte {} of the decompressed chunk at byte {}", position, chunk_.record_offset);
}

std::optional<LogMessage> Rosbag1Reader::NextInChunk(bool deliver,
                                                     std::unordered_map<std::uint32_t, std::size_t>* counts) {
  const std::size_t start = chunk_.position;
  const std::string location = LocationInChunk(start);
  ByteCursor cursor(ByteSpan(chunk_.bytes).subspan(start),
                    fmt::format("{}: record {}", file_.Name(), location));
  const auto header_size = cursor.Read<std::uint32_t>("header length");
  const ByteSpan header_bytes = cursor.Take(header_size, "record header");
  const auto data_size = cursor.Read<std::uint32_t>("data length");
  const ByteSpan data = cursor.Take(data_size, "record data");
  chunk_.position = start + cursor.Position();

  const rosbag1::RecordHeader header(header_bytes, file_.Name(), location);
  if (header.Op() == static_cast<std::uint8_t>(Op::kConnection)) RegisterConnection(header, data);
  if (header.Op() != static_cast<std::uint8_t>(Op::kMessageData)) return std::nullopt;
  const std::uint32_t connection = header.RequiredU32("conn");
  const auto topic = topic_of_connection_.find(connection);
  if (topic == topic_of_connection_.end())
    throw InputError(fmt::format("{}: connection {} was not defined by a connection record before it",
                                 header.What(), connection));
  const TimeNs stamp_ns = header.RequiredTime("time");
  const std::size_t index = message_index_++;
  if (counts) ++(*counts)[connection];
  if (!deliver || !IsSelected(topic->second)) return std::nullopt;
  return LogMessage{topic->second, stamp_ns, {data.begin(), data.end()}, index, chunk_.record_offset};
}

bool Rosbag1Reader::IsSelected(std::size_t topic) const {
  return select_all_ || (topic < selected_.size() && selected_[topic]);
}

std::unique_ptr<LogReader> OpenRosbag1(const std::filesystem::path& path) {
  return std::make_unique<Rosbag1Reader>(path);
}

}  // namespace pgff::loaders

// MCAP writer -> reader round trips (compression none / lz4 / zstd, several chunks and channels), the
// reader without a summary or with the file cut, and files broken in one way each.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "bag/mcap_reader.h"
#include "bag/mcap_summary.h"
#include "bag/mcap_writer.h"
#include "msgs/cdr.h"
#include "pgff/common/error.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Written {
  std::uint16_t channel;
  TimeNs stamp_ns;
  std::vector<std::uint8_t> data;
};

const std::vector<std::pair<std::string, std::string>> kTopics = {{"/points", "sensor_msgs/msg/PointCloud2"},
                                                                  {"/imu", "sensor_msgs/msg/Imu"},
                                                                  {"/pose", "geometry_msgs/msg/PoseStamped"}};

// 300 messages over the three topics with sizes 1..~1500 bytes and stamps that are not all in order.
std::vector<Written> MakeMessages() {
  std::vector<Written> messages;
  for (int i = 0; i < 300; ++i) {
    Written m{
        static_cast<std::uint16_t>(i % 3), 1'700'000'000'000'000'000 + i * 1'000'003 - (i % 7) * 10, {}};
    m.data.resize(1 + (i * 37) % 1500);
    for (std::size_t k = 0; k < m.data.size(); ++k) m.data[k] = static_cast<std::uint8_t>(i * 31 + k * 7);
    messages.push_back(std::move(m));
  }
  return messages;
}

fs::path WriteMcap(const std::string& name, McapWriterOptions options, const std::vector<Written>& messages) {
  const fs::path path = test::MakeTempDir("mcap_" + name) / "test.mcap";
  McapWriter writer(path, options);
  for (const auto& [topic, type] : kTopics) writer.AddRos2Topic(topic, type);
  for (const Written& m : messages) writer.Write(m.channel, m.stamp_ns, m.data);
  writer.Close();
  return path;
}

std::vector<std::uint8_t> ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void WriteBytes(const fs::path& path, const std::vector<std::uint8_t>& bytes, std::size_t size) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), size);
}

// The chunk offsets and the data section end the file's own summary gives.
mcap::FileIndex IndexOf(const fs::path& path) {
  mcap::McapFile file(path);
  mcap::Header header;
  const std::uint64_t data_start = mcap::ReadStart(file, header);
  EXPECT_EQ(header.profile, "ros2");
  std::string why_not;
  auto index = mcap::ReadSummary(file, data_start, why_not);
  EXPECT_TRUE(index.has_value()) << why_not;
  return index ? *index : mcap::FileIndex{};
}

void ExpectMessagesExact(LogReader& reader, const std::vector<Written>& expected) {
  std::size_t i = 0;
  while (auto message = reader.Next()) {
    ASSERT_LT(i, expected.size());
    EXPECT_EQ(message->topic, expected[i].channel) << "message " << i;
    EXPECT_EQ(message->log_stamp_ns, expected[i].stamp_ns) << "message " << i;
    EXPECT_EQ(message->data, expected[i].data) << "message " << i;
    EXPECT_EQ(message->index, i);
    ++i;
  }
  EXPECT_EQ(i, expected.size());
}

std::string InputErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no InputError)";
}

class McapRoundTripTest : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTripTest, WrittenMessagesReadBackExactlyWithTopicsAndCounts) {
  const std::vector<Written> messages = MakeMessages();
  const fs::path path = WriteMcap("roundtrip", {GetParam(), 16 * 1024}, messages);
  EXPECT_GE(IndexOf(path).chunk_channels.size(), 5u);  // several chunks, each indexed
  const auto reader = OpenMcap(path);
  EXPECT_EQ(reader->FormatName(), "MCAP");
  EXPECT_TRUE(reader->Warnings().empty());
  ASSERT_EQ(reader->Topics().size(), 3u);
  for (std::size_t t = 0; t < 3; ++t) {
    const LogTopic& topic = reader->Topics()[t];
    EXPECT_EQ(topic.name, kTopics[t].first);
    EXPECT_EQ(topic.type, kTopics[t].second);
    EXPECT_EQ(topic.serialization, Serialization::kCdr);
    EXPECT_EQ(topic.definition, msgs::cdr::Definition(kTopics[t].second));
    EXPECT_EQ(topic.message_count, 100u);
  }
  ExpectMessagesExact(*reader, messages);
}

TEST_P(McapRoundTripTest, SelectedTopicAloneIsReturned) {
  const std::vector<Written> messages = MakeMessages();
  const fs::path path = WriteMcap("select", {GetParam(), 16 * 1024}, messages);
  const auto reader = OpenMcap(path);
  reader->SelectTopics({1});
  std::vector<Written> expected;
  for (const Written& m : messages)
    if (m.channel == 1) expected.push_back(m);
  ExpectMessagesExact(*reader, expected);
}

TEST_P(McapRoundTripTest, FileWithoutSummaryIsScannedWithAWarning) {
  const std::vector<Written> messages = MakeMessages();
  McapWriterOptions options{GetParam(), 16 * 1024};
  options.write_summary = false;
  const auto reader = OpenMcap(WriteMcap("no_summary", options, messages));
  ASSERT_EQ(reader->Warnings().size(), 1u);
  EXPECT_THAT(reader->Warnings()[0], HasSubstr("no summary section"));
  ASSERT_EQ(reader->Topics().size(), 3u);
  EXPECT_EQ(reader->Topics()[2].message_count, 100u);  // counted by the scan
  ExpectMessagesExact(*reader, messages);
}

TEST_P(McapRoundTripTest, FileCutAtTheSummaryIsScannedWithAWarning) {
  const std::vector<Written> messages = MakeMessages();
  const fs::path path = WriteMcap("cut_summary", {GetParam(), 16 * 1024}, messages);
  const std::uint64_t summary_start = IndexOf(path).data_end;
  WriteBytes(path, ReadBytes(path), summary_start);
  const auto reader = OpenMcap(path);
  ASSERT_FALSE(reader->Warnings().empty());
  EXPECT_THAT(reader->Warnings()[0], HasSubstr("truncated"));
  ASSERT_EQ(reader->Topics().size(), 3u);
  EXPECT_EQ(reader->Topics()[0].type, "sensor_msgs/msg/PointCloud2");
  ExpectMessagesExact(*reader, messages);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTripTest,
                         ::testing::Values(Compression::kNone, Compression::kLz4, Compression::kZstd),
                         [](const auto& compression) {
                           return std::string(compression.param == Compression::kNone  ? "None"
                                              : compression.param == Compression::kLz4 ? "Lz4"
                                                                                       : "Zstd");
                         });

TEST(McapReaderTest, FileCutInAChunkReturnsTheMessagesBeforeThenNamesTheChunkOffset) {
  const std::vector<Written> messages = MakeMessages();
  const fs::path path = WriteMcap("cut_chunk", {Compression::kZstd, 16 * 1024}, messages);
  const mcap::FileIndex index = IndexOf(path);
  ASSERT_GE(index.chunk_channels.size(), 3u);
  const std::uint64_t third_chunk = std::next(index.chunk_channels.begin(), 2)->first;
  std::size_t before_cut = 0;  // messages of the first two chunks
  for (auto reader = OpenMcap(path); auto message = reader->Next();)
    before_cut += message->file_offset < third_chunk;
  ASSERT_GT(before_cut, 0u);
  WriteBytes(path, ReadBytes(path), third_chunk + 100);

  const auto reader = OpenMcap(path);
  EXPECT_FALSE(reader->Warnings().empty());
  std::vector<Written> expected(messages.begin(), messages.begin() + static_cast<std::ptrdiff_t>(before_cut));
  std::size_t returned = 0;
  const std::string error = InputErrorOf([&] {
    while (auto message = reader->Next()) {
      ASSERT_LT(returned, expected.size());
      EXPECT_EQ(message->data, expected[returned].data);
      ++returned;
    }
  });
  EXPECT_EQ(returned, before_cut);
  EXPECT_THAT(error, HasSubstr(fmt::format("record at byte {}", third_chunk)));
  EXPECT_THAT(error, HasSubstr("truncated"));
}

// Offsets in a chunk record: opcode + length (9), then start, end, uncompressed size (8 each), CRC (4).
constexpr std::size_t kChunkCrcOffset = 9 + 24;
constexpr std::size_t kChunkCompressionOffset = kChunkCrcOffset + 4 + 4;  // after the string's length

TEST(McapReaderTest, UnknownChunkCompressionIsAnInputErrorNamingIt) {
  const fs::path path = WriteMcap("unknown_compression", {Compression::kZstd, 16 * 1024}, MakeMessages());
  const std::uint64_t first_chunk = IndexOf(path).chunk_channels.begin()->first;
  std::vector<std::uint8_t> bytes = ReadBytes(path);
  ASSERT_EQ(std::string(bytes.begin() + first_chunk + kChunkCompressionOffset,
                        bytes.begin() + first_chunk + kChunkCompressionOffset + 4),
            "zstd");
  bytes[first_chunk + kChunkCompressionOffset + 1] = 'q';  // "zqtd"
  WriteBytes(path, bytes, bytes.size());
  const auto reader = OpenMcap(path);
  const std::string error = InputErrorOf([&] { reader->Next(); });
  EXPECT_THAT(error, HasSubstr("'zqtd'"));
  EXPECT_THAT(error, HasSubstr(fmt::format("chunk at byte {}", first_chunk)));
}

TEST(McapReaderTest, BadMagicIsAnInputError) {
  const fs::path path = WriteMcap("bad_magic", {Compression::kNone, 16 * 1024}, MakeMessages());
  std::vector<std::uint8_t> bytes = ReadBytes(path);
  bytes[1] = 'N';
  WriteBytes(path, bytes, bytes.size());
  EXPECT_THAT(InputErrorOf([&] { OpenMcap(path); }), HasSubstr("not an MCAP file"));
}

TEST(McapReaderTest, ChunkCrcMismatchIsAnInputErrorNamingTheChunk) {
  const fs::path path = WriteMcap("crc", {Compression::kNone, 16 * 1024}, MakeMessages());
  const std::uint64_t second_chunk = std::next(IndexOf(path).chunk_channels.begin())->first;
  std::vector<std::uint8_t> bytes = ReadBytes(path);
  // Uncompressed records start after the empty compression string and the records length; the first
  // message's data after its 9-byte prefix and 22-byte header.
  bytes[second_chunk + kChunkCompressionOffset + 8 + 9 + 22] ^= 0x5A;
  WriteBytes(path, bytes, bytes.size());
  const auto reader = OpenMcap(path);
  const std::string error = InputErrorOf([&] {
    while (reader->Next()) {
    }
  });
  EXPECT_THAT(error, HasSubstr(fmt::format("chunk at byte {}: CRC mismatch", second_chunk)));
}

TEST(McapReaderTest, ChunkLargerThanTheCeilingIsRejectedBeforeAllocating) {
  const fs::path path = WriteMcap("ceiling", {Compression::kZstd, 16 * 1024}, MakeMessages());
  const auto reader = OpenMcap(path, McapReaderOptions{1024});
  EXPECT_THAT(InputErrorOf([&] { reader->Next(); }), HasSubstr("exceeds the limit of 1024 bytes"));
}

TEST(McapReaderTest, Ros1ChannelsAreReadAsRos1AndOtherEncodingsAreLeftOutWithAWarning) {
  const fs::path path = test::MakeTempDir("mcap_encodings") / "test.mcap";
  {
    McapWriter writer(path, {Compression::kLz4, 1024});
    const std::uint16_t schema = writer.AddSchema("std_msgs/String", "ros1msg", "string data\n");
    const std::uint16_t ros1 = writer.AddChannel(schema, "/chatter", "ros1");
    const std::uint16_t json = writer.AddChannel(0, "/diagnostics", "json");
    const std::vector<std::uint8_t> ros1_text = {2, 0, 0, 0, 'h', 'i'}, json_text = {'{', '}'};
    writer.Write(json, 5, json_text);
    writer.Write(ros1, 10, ros1_text);
    writer.Close();
  }
  const auto reader = OpenMcap(path);
  ASSERT_EQ(reader->Topics().size(), 1u);
  EXPECT_EQ(reader->Topics()[0].name, "/chatter");
  EXPECT_EQ(reader->Topics()[0].type, "std_msgs/String");
  EXPECT_EQ(reader->Topics()[0].definition, "string data\n");
  EXPECT_EQ(reader->Topics()[0].serialization, Serialization::kRos1);
  ASSERT_EQ(reader->Warnings().size(), 1u);
  EXPECT_THAT(reader->Warnings()[0], HasSubstr("\"json\""));
  const auto message = reader->Next();
  ASSERT_TRUE(message.has_value());
  EXPECT_EQ(message->log_stamp_ns, 10);
  EXPECT_EQ(message->data, (std::vector<std::uint8_t>{2, 0, 0, 0, 'h', 'i'}));
  EXPECT_FALSE(reader->Next().has_value());
}

}  // namespace
}  // namespace pgff::loaders

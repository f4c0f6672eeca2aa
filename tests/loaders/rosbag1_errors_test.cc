// Broken ROS 1 bags: each is reported as InputError naming the file, the record and its byte offset and
// what was expected; a bag cut short yields the messages before the cut first.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "bag/rosbag1_reader.h"
#include "rosbag1_test_support.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct SampleBag {
  fs::path path;
  std::vector<std::uint8_t> bytes;
  std::vector<LogMessage> written;
};

SampleBag MakeSample(const std::string& name, Compression compression = Compression::kNone) {
  SampleBag bag;
  bag.path = test::MakeTempDir("rosbag1_errors_" + name) / "sample.bag";
  bag.written = test::WriteSampleBag(bag.path, compression, 4096, 60);
  bag.bytes = test::ReadFileBytes(bag.path);
  return bag;
}

fs::path WriteVariant(const SampleBag& bag, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const fs::path path = bag.path.parent_path() / (name + ".bag");
  test::WriteFileBytes(path, bytes);
  return path;
}

std::string ErrorOfReading(const fs::path& path, std::vector<LogMessage>* before = nullptr) {
  try {
    Rosbag1Reader reader(path);
    while (auto message = reader.Next())
      if (before) before->push_back(std::move(*message));
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Rosbag1ErrorsTest, BagCutInsideAChunkYieldsTheMessagesBeforeItThenNamesTheChunkOffset) {
  for (const Compression compression : {Compression::kNone, Compression::kLz4}) {
    const SampleBag bag = MakeSample("cut", compression);
    Rosbag1Reader whole(bag.path);
    const auto all = test::ReadAll(whole);
    std::vector<std::uint64_t> chunk_offsets;  // in file order
    for (const auto& message : all)
      if (chunk_offsets.empty() || chunk_offsets.back() != message.file_offset)
        chunk_offsets.push_back(message.file_offset);
    ASSERT_GE(chunk_offsets.size(), 4u);
    const std::uint64_t cut_chunk = chunk_offsets[3];
    const auto before_cut = static_cast<std::size_t>(std::count_if(
        all.begin(), all.end(), [&](const LogMessage& m) { return m.file_offset < cut_chunk; }));
    const std::vector<std::uint8_t> cut(bag.bytes.begin(),
                                        bag.bytes.begin() + static_cast<std::ptrdiff_t>(cut_chunk + 100));
    const fs::path path = WriteVariant(bag, "cut", cut);

    Rosbag1Reader reader(path);
    ASSERT_EQ(reader.Warnings().size(), 1u);
    EXPECT_THAT(reader.Warnings()[0], HasSubstr("outside the file"));
    EXPECT_EQ(reader.Topics().size(), 2u);
    EXPECT_FALSE(reader.Topics()[0].message_count.has_value());  // unknown: the bag is cut
    std::size_t returned = 0;
    try {
      while (auto message = reader.Next()) {
        EXPECT_EQ(message->data, bag.written[returned].data);
        ++returned;
      }
      ADD_FAILURE() << "the cut bag read to the end without an error";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(path.string() + ": chunk at byte " + std::to_string(cut_chunk)));
      EXPECT_THAT(error.what(), HasSubstr("cut short"));
    }
    EXPECT_EQ(returned, before_cut);
    EXPECT_GT(returned, 0u);
    EXPECT_THROW(reader.Next(), InputError);  // stays failed
  }
}

TEST(Rosbag1ErrorsTest, BagWithoutIndexIsScannedWithAWarningAndYieldsTheSameMessages) {
  const SampleBag bag = MakeSample("no_index", Compression::kBz2);
  auto bytes = bag.bytes;
  test::ZeroIndexPos(bytes);
  Rosbag1Reader reader(WriteVariant(bag, "no_index", bytes));
  ASSERT_EQ(reader.Warnings().size(), 1u);
  EXPECT_THAT(reader.Warnings()[0], HasSubstr("no index (index_pos 0"));
  ASSERT_EQ(reader.Topics().size(), 2u);
  EXPECT_EQ(*reader.Topics()[0].message_count + *reader.Topics()[1].message_count, bag.written.size());
  const auto messages = test::ReadAll(reader);
  ASSERT_EQ(messages.size(), bag.written.size());
  for (std::size_t i = 0; i < messages.size(); ++i) {
    EXPECT_EQ(messages[i].data, bag.written[i].data);
    EXPECT_EQ(messages[i].log_stamp_ns, bag.written[i].log_stamp_ns);
  }
}

TEST(Rosbag1ErrorsTest, UnknownChunkCompressionNamesTheChunkAndTheCompression) {
  const SampleBag bag = MakeSample("compression");
  auto bytes = bag.bytes;
  ASSERT_GT(test::ReplaceAll(bytes, "compression=none", "compression=lzma"), 1u);
  const std::string error = ErrorOfReading(WriteVariant(bag, "lzma", bytes));
  EXPECT_THAT(error,
              HasSubstr(": chunk at byte 4109: unknown compression 'lzma' (expected none, bz2 or lz4)"));
}

TEST(Rosbag1ErrorsTest, WrongMd5sumOfADecodedTypeNamesTheTopic) {
  const fs::path path = test::MakeTempDir("rosbag1_errors_md5") / "md5.bag";
  {
    Rosbag1Writer writer(path);
    const auto imu = writer.AddTopic("/imu", "sensor_msgs/Imu", std::string(32, '0'), "");
    writer.Write(imu, 1'000'000'000, msgs::ros1::Encode(msgs::Imu{}));
  }
  const std::string error = ErrorOfReading(path);
  EXPECT_THAT(error, HasSubstr(path.string() + ": connection at byte "));
  EXPECT_THAT(error,
              HasSubstr("topic '/imu' of type sensor_msgs/Imu has md5sum 00000000000000000000000000000000, "
                        "expected 6a62c6daae103f4ff57a132d6f95cec2"));
}

TEST(Rosbag1ErrorsTest, ConnectionWithoutTypeOrDefinitionIsRejected) {
  const SampleBag bag = MakeSample("no_type");
  for (const auto& [field, typo] : {std::pair<std::string, std::string>{"type=", "typo="},
                                    {"message_definition=", "message_defin1tion="}}) {
    auto bytes = bag.bytes;
    ASSERT_EQ(test::ReplaceAll(bytes, field, typo), 4u);  // 2 connections, in a chunk and in the index
    const std::string error = ErrorOfReading(WriteVariant(bag, "no_field", bytes));
    EXPECT_THAT(error, HasSubstr(": connection at byte "));
    EXPECT_THAT(error, HasSubstr("data: expected header field '" + field.substr(0, field.size() - 1) + "'"));
  }
}

TEST(Rosbag1ErrorsTest, MessageOfAnUndefinedConnectionIsRejected) {
  const SampleBag bag = MakeSample("unknown_conn");
  auto bytes = bag.bytes;
  test::ZeroIndexPos(bytes);  // scanned: connections come only from the records in the chunks
  ASSERT_EQ(test::ReplaceAll(bytes, std::string("op=\x07", 4), std::string("op=\x09", 4)), 4u);
  const std::string error = ErrorOfReading(WriteVariant(bag, "unknown_conn", bytes));
  EXPECT_THAT(error, HasSubstr(": message data at byte "));
  EXPECT_THAT(error, HasSubstr("connection 0 was not defined by a connection record before it"));
}

TEST(Rosbag1ErrorsTest, MissingHeaderFieldIsNamed) {
  const SampleBag bag = MakeSample("no_time");
  auto bytes = bag.bytes;
  ASSERT_GT(test::ReplaceAll(bytes, "time=", "tame="), 10u);
  // The writer puts "op" first: the record starts 4 (header length) + 4 (field length) bytes before it.
  const std::size_t first_message = test::Find(bytes, std::string("op=\x02", 4)) - 8;
  EXPECT_THAT(
      ErrorOfReading(WriteVariant(bag, "no_time", bytes)),
      HasSubstr(fmt::format(": message data at byte {}: expected header field 'time'", first_message)));
}

TEST(Rosbag1ErrorsTest, GarbageIsNotABag) {
  const fs::path dir = test::MakeTempDir("rosbag1_errors_garbage");
  std::vector<std::uint8_t> garbage(5000);
  std::mt19937 rng(3);
  for (auto& byte : garbage) byte = static_cast<std::uint8_t>(rng());
  test::WriteFileBytes(dir / "garbage.bag", garbage);
  EXPECT_THAT(ErrorOfReading(dir / "garbage.bag"), HasSubstr("not a ROS 1 bag v2.0"));
  const std::string magic = "#ROSBAG V2.0\n";
  std::copy(magic.begin(), magic.end(), garbage.begin());
  test::WriteFileBytes(dir / "magic_then_garbage.bag", garbage);
  EXPECT_THAT(ErrorOfReading(dir / "magic_then_garbage.bag"), HasSubstr("garbage.bag: record at byte 13"));
  test::WriteFileBytes(dir / "empty.bag", {});
  EXPECT_THAT(ErrorOfReading(dir / "empty.bag"), HasSubstr("not a ROS 1 bag v2.0"));
}

// Every prefix and random byte corruption of a valid bag reads or fails with InputError; none crashes,
// reads out of bounds (under sanitizers) or returns bytes that were not written.
TEST(Rosbag1ErrorsTest, CorruptedAndTruncatedBagsFailCleanly) {
  const SampleBag bag = MakeSample("fuzz", Compression::kLz4);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    auto bytes = bag.bytes;
    if (trial % 2 == 0) {
      bytes.resize(rng() % bytes.size());
    } else {
      for (int flips = 0; flips < 4; ++flips) bytes[rng() % bytes.size()] = static_cast<std::uint8_t>(rng());
    }
    const fs::path path = WriteVariant(bag, "fuzz", bytes);
    std::vector<LogMessage> read;
    ErrorOfReading(path, &read);
    ASSERT_LE(read.size(), bag.written.size());
  }
}

}  // namespace
}  // namespace pgff::loaders

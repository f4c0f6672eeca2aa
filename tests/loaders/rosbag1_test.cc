// The ROS 1 bag reader on the real Ouster bag of ../shared/data (an uncompressed bag v2.0 of one chunk
// at byte 4109 holding 3 connections and 43 messages, indexed), and writer -> reader round trips.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "bag/rosbag1_reader.h"
#include "bag/rosbag1_writer.h"
#include "msgs/ros1_serialization.h"
#include "rosbag1_test_support.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;

constexpr const char* kOusterBag = "bags/ros1_ouster/512x10_raw.bag";
// Ouster RNG15_RFL8_NIR8 profile, OS-0-128 in 512x10: 32 B packet header + 16 columns x (12 B column
// header + 128 pixels x 4 B) + 32 B footer (Ouster firmware 2.3 user manual, "Lidar Data Format").
constexpr std::size_t kLidarPacketBytes = 32 + 16 * (12 + 128 * 4) + 32;
constexpr std::size_t kLegacyImuPacketBytes = 48;
constexpr TimeNs kFirstStampNs = 1723828414279578824;
constexpr TimeNs kLastStampNs = 1723828414376097122;

TEST(Rosbag1RealBagTest, OusterBagListsItsThreeConnectionsWithTypesMd5sumsAndIndexCounts) {
  PGFF_REQUIRE_SHARED_DATA(path, kOusterBag);
  const Rosbag1Reader reader(path);
  EXPECT_TRUE(reader.Warnings().empty());
  const auto& topics = reader.Topics();
  ASSERT_EQ(topics.size(), 3u);
  EXPECT_EQ(topics[0].name, "/os_node0/imu_packets");
  EXPECT_EQ(topics[1].name, "/os_node0/lidar_packets");
  EXPECT_EQ(topics[2].name, "/os_node0/metadata");
  EXPECT_EQ(topics[0].type, "ouster_ros/PacketMsg");
  EXPECT_EQ(topics[1].type, "ouster_ros/PacketMsg");
  EXPECT_EQ(topics[2].type, "std_msgs/String");
  EXPECT_EQ(topics[1].md5sum, "4f7b5949e76f86d01e96b0e33ba9b5e3");
  EXPECT_EQ(topics[2].md5sum, "992ce8a1687cec8c8bd883ec73ca41d1");
  EXPECT_EQ(topics[1].definition, "uint8[] buf\n");
  EXPECT_EQ(topics[0].message_count, 10u);
  EXPECT_EQ(topics[1].message_count, 32u);
  EXPECT_EQ(topics[2].message_count, 1u);
}

TEST(Rosbag1RealBagTest, OusterBagMessagesHaveThePacketSizesAndTimeSpanOfThe512x10Mode) {
  PGFF_REQUIRE_SHARED_DATA(path, kOusterBag);
  Rosbag1Reader reader(path);
  const auto messages = test::ReadAll(reader);
  ASSERT_EQ(messages.size(), 43u);
  std::map<std::size_t, std::size_t> count_by_topic;
  std::set<std::size_t> lidar_sizes, imu_sizes;
  TimeNs earliest = messages.front().log_stamp_ns, latest = earliest;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const LogMessage& message = messages[i];
    EXPECT_EQ(message.index, i);
    EXPECT_EQ(message.file_offset, 4109u);  // the bag's one chunk
    ++count_by_topic[message.topic];
    earliest = std::min(earliest, message.log_stamp_ns);
    latest = std::max(latest, message.log_stamp_ns);
    if (message.topic == 2) continue;
    const auto packet = msgs::ros1::DecodePacket(message.data, "packet");
    (message.topic == 1 ? lidar_sizes : imu_sizes).insert(packet.buf.size());
  }
  EXPECT_THAT(count_by_topic, ElementsAre(std::pair<const std::size_t, std::size_t>{0, 10},
                                          std::pair<const std::size_t, std::size_t>{1, 32},
                                          std::pair<const std::size_t, std::size_t>{2, 1}));
  EXPECT_THAT(lidar_sizes, ElementsAre(kLidarPacketBytes));
  EXPECT_THAT(imu_sizes, ElementsAre(kLegacyImuPacketBytes));
  EXPECT_EQ(messages.front().log_stamp_ns, kFirstStampNs);
  EXPECT_EQ(earliest, kFirstStampNs);
  EXPECT_EQ(latest, kLastStampNs);
}

TEST(Rosbag1RealBagTest, OusterMetadataIsTheSensorJsonOfAnOs0With128BeamsIn512x10) {
  PGFF_REQUIRE_SHARED_DATA(path, kOusterBag);
  Rosbag1Reader reader(path);
  reader.SelectTopics({2});
  const auto messages = test::ReadAll(reader);
  ASSERT_EQ(messages.size(), 1u);
  const auto metadata = nlohmann::json::parse(msgs::ros1::DecodeString(messages[0].data, "metadata").data);
  for (const char* key : {"beam_intrinsics", "lidar_data_format", "config_params", "sensor_info",
                          "imu_intrinsics", "lidar_intrinsics"})
    EXPECT_TRUE(metadata.contains(key)) << key;
  EXPECT_EQ(metadata["config_params"]["lidar_mode"], "512x10");
  EXPECT_EQ(metadata["lidar_data_format"]["udp_profile_lidar"], "RNG15_RFL8_NIR8");
  EXPECT_EQ(metadata["lidar_data_format"]["pixels_per_column"], 128);
  EXPECT_EQ(metadata["lidar_data_format"]["columns_per_packet"], 16);
  EXPECT_EQ(metadata["sensor_info"]["prod_line"], "OS-0-128");
}

TEST(Rosbag1RealBagTest, ScanningWithoutIndexReadsTheSameMessagesAsTheIndexedRead) {
  PGFF_REQUIRE_SHARED_DATA(path, kOusterBag);
  const fs::path copy = test::MakeTempDir("rosbag1_real_scan") / "no_index.bag";
  auto bytes = test::ReadFileBytes(path);
  test::ZeroIndexPos(bytes);
  test::WriteFileBytes(copy, bytes);

  Rosbag1Reader indexed(path), scanned(copy);
  ASSERT_EQ(scanned.Warnings().size(), 1u);
  EXPECT_THAT(scanned.Warnings()[0], ::testing::HasSubstr("no index"));
  ASSERT_EQ(scanned.Topics().size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(scanned.Topics()[i].name, indexed.Topics()[i].name);
    EXPECT_EQ(scanned.Topics()[i].message_count, indexed.Topics()[i].message_count);
  }
  const auto from_index = test::ReadAll(indexed), from_scan = test::ReadAll(scanned);
  ASSERT_EQ(from_scan.size(), from_index.size());
  for (std::size_t i = 0; i < from_scan.size(); ++i) {
    EXPECT_EQ(from_scan[i].topic, from_index[i].topic);
    EXPECT_EQ(from_scan[i].log_stamp_ns, from_index[i].log_stamp_ns);
    EXPECT_EQ(from_scan[i].data, from_index[i].data);
  }
}

class Rosbag1RoundTripTest : public ::testing::TestWithParam<Compression> {};

TEST_P(Rosbag1RoundTripTest, ReaderReturnsEveryWrittenMessageWithItsBytesStampAndTopicAcrossChunks) {
  const fs::path path = test::MakeTempDir("rosbag1_round_trip") / "out.bag";
  const auto written = test::WriteSampleBag(path, GetParam(), /*chunk_bytes=*/4096, /*messages=*/300);
  Rosbag1Reader reader(path);
  EXPECT_TRUE(reader.Warnings().empty());
  ASSERT_EQ(reader.Topics().size(), 2u);
  EXPECT_EQ(reader.Topics()[0].name, "/points");
  EXPECT_EQ(reader.Topics()[1].type, "sensor_msgs/Imu");
  EXPECT_EQ(reader.Topics()[0].definition, msgs::ros1::Definition("sensor_msgs/PointCloud2"));
  std::size_t expected_points = 0;
  for (const auto& message : written) expected_points += message.topic == 0;
  EXPECT_EQ(reader.Topics()[0].message_count, expected_points);
  EXPECT_EQ(reader.Topics()[1].message_count, written.size() - expected_points);

  const auto messages = test::ReadAll(reader);
  ASSERT_EQ(messages.size(), written.size());
  std::set<std::uint64_t> chunks;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    EXPECT_EQ(messages[i].topic, written[i].topic) << i;
    EXPECT_EQ(messages[i].log_stamp_ns, written[i].log_stamp_ns) << i;
    EXPECT_EQ(messages[i].data, written[i].data) << i;
    chunks.insert(messages[i].file_offset);
  }
  EXPECT_GT(chunks.size(), 10u);
  EXPECT_EQ(*chunks.begin(), 13u + 4096u);  // the first chunk follows the 4096-byte bag header record
}

TEST_P(Rosbag1RoundTripTest, SelectedTopicOnlyIsReturnedInFileOrder) {
  const fs::path path = test::MakeTempDir("rosbag1_select") / "out.bag";
  const auto written = test::WriteSampleBag(path, GetParam(), 4096, 120);
  Rosbag1Reader reader(path);
  reader.SelectTopics({1});
  std::vector<TimeNs> expected;
  for (const auto& message : written)
    if (message.topic == 1) expected.push_back(message.log_stamp_ns);
  std::vector<TimeNs> read;
  for (const auto& message : test::ReadAll(reader)) {
    EXPECT_EQ(message.topic, 1u);
    read.push_back(message.log_stamp_ns);
  }
  EXPECT_EQ(read, expected);
}

INSTANTIATE_TEST_SUITE_P(Compressions, Rosbag1RoundTripTest,
                         ::testing::Values(Compression::kNone, Compression::kBz2, Compression::kLz4),
                         [](const auto& param_info) {
                           return std::string(param_info.param == Compression::kNone  ? "None"
                                              : param_info.param == Compression::kBz2 ? "Bz2"
                                                                                      : "Lz4");
                         });

TEST(Rosbag1WriterTest, BagHeaderRecordIsPaddedTo4096BytesAndPointsAtTheIndex) {
  const fs::path path = test::MakeTempDir("rosbag1_header") / "out.bag";
  test::WriteSampleBag(path, Compression::kNone, 4096, 10);
  const auto bytes = test::ReadFileBytes(path);
  ASSERT_GT(bytes.size(), 4109u);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 13), "#ROSBAG V2.0\n");
  const std::uint32_t header_len = test::U32At(bytes, 13);
  const std::uint32_t data_len = test::U32At(bytes, 13 + 4 + header_len);
  EXPECT_EQ(4 + header_len + 4 + data_len, 4096u);
  const std::uint64_t index_pos = test::IndexPos(bytes);
  ASSERT_LT(index_pos, bytes.size());
  // The index starts with the connection record of connection 0 (op 0x07).
  const std::string index_head(bytes.begin() + static_cast<std::ptrdiff_t>(index_pos),
                               bytes.begin() + static_cast<std::ptrdiff_t>(index_pos) + 64);
  EXPECT_NE(index_head.find(std::string("op=\x07", 4)), std::string::npos);
}

// roslz4 (ROS 1's lz4) reads only frames with independent blocks, a content checksum and no content size.
TEST(Rosbag1WriterTest, Lz4ChunksAreFramesThatRoslz4Accepts) {
  const fs::path path = test::MakeTempDir("rosbag1_lz4_frame") / "out.bag";
  test::WriteSampleBag(path, Compression::kLz4, 4096, 10);
  const auto bytes = test::ReadFileBytes(path);
  const std::size_t frame = test::Find(bytes, "\x04\x22\x4d\x18");  // LZ4 frame magic 0x184D2204
  ASSERT_NE(frame, std::string::npos);
  const std::uint8_t flags = bytes[frame + 4];
  EXPECT_EQ(flags >> 6, 1);                               // version 01
  EXPECT_EQ((flags >> 5) & 1, 1);                         // block independence
  EXPECT_EQ((flags >> 4) & 1, 0);                         // no block checksum
  EXPECT_EQ((flags >> 3) & 1, 0);                         // no content size
  EXPECT_EQ((flags >> 2) & 1, 1);                         // content checksum
  const int block_size_id = (bytes[frame + 5] >> 4) & 7;  // liblz4 shrinks it to fit a small chunk
  EXPECT_GE(block_size_id, 4);
  EXPECT_LE(block_size_id, 7);
}

TEST(Rosbag1WriterTest, ZstdIsRejectedBecauseRos1CannotReadIt) {
  const fs::path path = test::MakeTempDir("rosbag1_zstd") / "out.bag";
  EXPECT_THROW(Rosbag1Writer(path, Compression::kZstd), InputError);
}

}  // namespace
}  // namespace pgff::loaders

// The real logs of the shared data through the one entry point users have (OpenSequence): the ROS 1 bag of
// Ouster packets against a pcap made of the same packets (the two paths, bag + metadata topic and pcap +
// metadata file, must give the same frames), the ROS 2 bags of Velodyne packets, and the topic table.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "bag/log_reader.h"
#include "msgs/decode.h"
#include "pgff/loaders/inspect_log.h"
#include "pgff/loaders/open_sequence.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOusterBag = "bags/ros1_ouster/512x10_raw.bag";
constexpr const char* kVlp16Bag = "bags/ros2_velodyne/nebula_velodyne_vlp16/1673400471837873222";
constexpr const char* kVlp32Bag = "bags/ros2_velodyne/nebula_velodyne_vlp32/1713492677464078412";

// A classic pcap of UDP datagrams (Ethernet + IPv4 + UDP, microsecond stamps), written by hand so that the
// pcap path reads exactly the bytes the bag holds.
class PcapWriter {
 public:
  explicit PcapWriter(const fs::path& path) : out_(path, std::ios::binary) {
    const std::uint32_t header[6] = {0xa1b2c3d4, 0x00040002, 0, 0, 262144, 1};
    out_.write(reinterpret_cast<const char*>(header), sizeof header);
  }
  void Write(TimeNs stamp_ns, std::uint16_t port, const std::vector<std::uint8_t>& payload) {
    std::vector<std::uint8_t> frame(14 + 20 + 8 + payload.size(), 0);
    frame[12] = 0x08;  // IPv4
    std::uint8_t* ip = frame.data() + 14;
    ip[0] = 0x45;
    Be16(ip + 2, static_cast<std::uint16_t>(20 + 8 + payload.size()));
    ip[9] = 17;  // UDP
    std::uint8_t* udp = ip + 20;
    Be16(udp, port);
    Be16(udp + 2, port);
    Be16(udp + 4, static_cast<std::uint16_t>(8 + payload.size()));
    std::memcpy(udp + 8, payload.data(), payload.size());
    const std::uint32_t record[4] = {static_cast<std::uint32_t>(stamp_ns / kNsPerSecond),
                                     static_cast<std::uint32_t>(stamp_ns % kNsPerSecond / 1000),
                                     static_cast<std::uint32_t>(frame.size()),
                                     static_cast<std::uint32_t>(frame.size())};
    out_.write(reinterpret_cast<const char*>(record), sizeof record);
    out_.write(reinterpret_cast<const char*>(frame.data()), static_cast<std::streamsize>(frame.size()));
  }

 private:
  static void Be16(std::uint8_t* p, std::uint16_t v) {
    p[0] = static_cast<std::uint8_t>(v >> 8);
    p[1] = static_cast<std::uint8_t>(v);
  }
  std::ofstream out_;
};

// The bag's packets as a pcap, on the UDP ports its metadata names, and its metadata topic as the JSON
// beside it. The bag stamps in nanoseconds, the pcap in microseconds: the host stamps differ by < 1 us.
fs::path BagAsPcap(const fs::path& bag, const fs::path& dir) {
  std::unique_ptr<LogReader> reader = OpenLogReader(bag);
  std::string metadata;
  std::vector<std::pair<bool, LogMessage>> packets;  // (is IMU, message)
  while (std::optional<LogMessage> m = reader->Next()) {
    const LogTopic& topic = reader->Topics()[m->topic];
    if (topic.name == "/os_node0/metadata") {
      metadata = msgs::DecodeString(topic, m->data, "metadata").data;
    } else {
      packets.emplace_back(topic.name == "/os_node0/imu_packets", std::move(*m));
    }
  }
  std::ofstream(dir / "from_bag.json") << metadata;
  const nlohmann::json json = nlohmann::json::parse(metadata);
  const nlohmann::json& ports = json.contains("config_params") ? json["config_params"] : json;
  const auto lidar_port = ports.at("udp_port_lidar").get<std::uint16_t>();
  const auto imu_port = ports.at("udp_port_imu").get<std::uint16_t>();
  const fs::path pcap = dir / "from_bag.pcap";
  PcapWriter writer(pcap);
  for (const auto& [imu, m] : packets) {
    const LogTopic& topic = reader->Topics()[m.topic];
    writer.Write(m.log_stamp_ns, imu ? imu_port : lidar_port,
                 msgs::DecodePacket(topic, m.data, "packet").buf);
  }
  return pcap;
}

TEST(RealLogs, OusterBagMapsAsThePcapOfItsPackets) {
  PGFF_REQUIRE_SHARED_DATA(bag, kOusterBag);
  const fs::path dir = test::MakeTempDir("ouster_bag_pcap");
  const fs::path pcap = BagAsPcap(bag, dir);
  auto from_bag = OpenSequence(bag);
  auto from_pcap = OpenSequence(pcap);
  EXPECT_EQ(from_bag->Info().format, "rosbag1");
  EXPECT_EQ(from_pcap->Info().format, "ouster-pcap");
  EXPECT_EQ(from_bag->Info().lidar_model, "OS-0-128");
  EXPECT_TRUE(from_bag->Info().has_imu);
  EXPECT_TRUE(from_bag->Info().has_point_time);
  ASSERT_TRUE(from_bag->Info().extrinsic_known) << "from the metadata topic";
  EXPECT_TRUE(from_bag->Info().T_imu_lidar.isApprox(from_pcap->Info().T_imu_lidar, 1e-12));
  EXPECT_NEAR(from_bag->Info().T_imu_lidar.translation().z(), 0.028535, 1e-6);  // the metadata's mm, in m
  std::size_t frames = 0;
  while (auto a = from_bag->Next()) {
    auto b = from_pcap->Next();
    ASSERT_TRUE(b);
    ASSERT_EQ(a->scan.Size(), b->scan.Size());
    for (std::size_t i = 0; i < a->scan.Size(); ++i) {
      ASSERT_EQ(a->scan.points_lidar[i], b->scan.points_lidar[i]) << "point " << i;
      ASSERT_EQ(a->scan.time_offset_s[i], b->scan.time_offset_s[i]) << "point " << i;
    }
    EXPECT_EQ(a->scan.Size(), 28751u);
    EXPECT_LE(std::abs(a->scan.start_stamp_ns - b->scan.start_stamp_ns), 1000)
        << "pcap stamps are microseconds";
    EXPECT_EQ(a->imu.size(), b->imu.size());
    ++frames;
  }
  EXPECT_EQ(frames, 1u);  // 32 packets of 16 columns: one 512-column frame
  EXPECT_FALSE(from_pcap->Next());
  fs::remove_all(dir);
}

TEST(RealLogs, Ros2VelodyneBagsGiveFullSweepsInTheRosFrame) {
  PGFF_REQUIRE_SHARED_DATA(vlp16, kVlp16Bag);
  PGFF_REQUIRE_SHARED_DATA(vlp32, kVlp32Bag);
  for (const auto& [path, model, min_points] :
       {std::tuple{vlp16, "VLP-16", std::size_t{14000}}, std::tuple{vlp32, "VLP-32C", std::size_t{26000}}}) {
    auto source = OpenSequence(path);
    EXPECT_EQ(source->Info().format, "ros2");
    EXPECT_EQ(source->Info().lidar_model, model);
    EXPECT_FALSE(source->Info().has_imu);
    EXPECT_TRUE(source->Info().has_point_time);
    std::size_t full = 0, frames = 0;
    TimeNs previous_end = 0;
    while (auto frame = source->Next()) {
      if (frame->scan.Size() >= min_points) ++full;
      EXPECT_GT(frame->scan.EndStampNs(), previous_end);
      previous_end = frame->scan.EndStampNs();
      ++frames;
    }
    EXPECT_GE(full, 3u) << path;
    EXPECT_GE(frames, full);
  }
}

TEST(RealLogs, TopicTableOfTheOusterBag) {
  PGFF_REQUIRE_SHARED_DATA(bag, kOusterBag);
  const LogTopicsReport report = InspectLogTopics(bag);
  EXPECT_EQ(report.format, "ROS 1 bag v2.0");
  EXPECT_EQ(report.messages, 43u);
  ASSERT_EQ(report.topics.size(), 3u);
  std::map<std::string, std::size_t> counts;
  for (const TopicStats& t : report.topics) counts[t.name] = t.messages;
  EXPECT_EQ(counts["/os_node0/lidar_packets"], 32u);
  EXPECT_EQ(counts["/os_node0/imu_packets"], 10u);
  EXPECT_EQ(counts["/os_node0/metadata"], 1u);
  EXPECT_NEAR(NsToSeconds(report.last_ns - report.first_ns), 0.096518, 1e-6);
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
}

TEST(RealLogs, PcapStreamsAreItsPortsAndDatagramSizes) {
  PGFF_REQUIRE_SHARED_DATA(pcap, "pcap/velodyne/monterey-first-100-packets.pcap");
  const LogTopicsReport report = InspectLogTopics(pcap);
  ASSERT_EQ(report.topics.size(), 2u);
  EXPECT_EQ(report.topics[0].name, "udp:2368");
  EXPECT_EQ(report.topics[0].type, "1206-byte datagrams");
  EXPECT_EQ(report.topics[0].messages, 2702u);          // data.README: 2702 data packets
  EXPECT_NEAR(report.topics[0].rate_hz, 1808.0, 30.0);  // 12 firings of 46.08 us per packet
  EXPECT_EQ(report.topics[1].name, "udp:8308");
  EXPECT_EQ(report.topics[1].messages, 299u);
  EXPECT_NEAR(report.topics[1].rate_hz, 200.0, 10.0);
}

}  // namespace
}  // namespace pgff::loaders

// fuzz_make_seeds SHARED_DATA CORPUS: small valid inputs for the harnesses, written into CORPUS/<harness>/
// (a build folder, never the repository). Logs and messages come from pgff's own writers and encoders;
// packet seeds are the first datagrams of the real pcaps in SHARED_DATA (skipped when it is absent).
// MakeSeedsMain is shared by the standalone fuzz_make_seeds (make_seeds_main.cc) and fuzz_all.
#include "make_seeds.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bag/mcap_writer.h"
#include "bag/rosbag1_writer.h"
#include "logs/pointcloud2_scan.h"
#include "msgs/cdr.h"
#include "msgs/ros1_serialization.h"
#include "msgs/tf_encode.h"
#include "packets/pcap_reader.h"

namespace fs = std::filesystem;
using namespace pgff::loaders;
using Blob = std::vector<std::uint8_t>;

namespace {

void Save(const fs::path& path, const Blob& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

Blob Load(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Blob(std::istreambuf_iterator<char>(in), {});
}

pgff::Scan SmallScan() {
  pgff::Scan scan;
  for (int i = 0; i < 8; ++i) {
    scan.points_lidar.emplace_back(1.0f + i, 0.5f * i, -0.25f * i);
    scan.intensity.push_back(10.0f * i);
    scan.ring.push_back(static_cast<std::uint16_t>(i % 4));
    scan.time_offset_s.push_back(0.01f * i);
  }
  scan.duration_s = 0.1;
  return scan;
}

struct Messages {
  msgs::PointCloud2 cloud = FromScan(SmallScan(), 1'000'000'000, "lidar");
  msgs::Imu imu;
  msgs::StampedPose pose;
  Messages() {
    imu.header.stamp_ns = 1'000'500'000;
    imu.linear_acceleration = {0.1, 0.2, 9.81};
    pose.header.stamp_ns = 1'001'000'000;
    pose.header.frame_id = "map";
    pose.child_frame_id = "base_link";
  }
};

void WriteMessageSeeds(const fs::path& corpus) {
  const Messages m;
  // Byte 0 picks the type (ros1_msgs_fuzzer.cc / cdr_msgs_fuzzer.cc order): 0 PointCloud2, 1 Imu,
  // 5 PoseStamped, 8 TFMessage.
  auto with_kind = [](std::uint8_t kind, Blob body) {
    body.insert(body.begin(), kind);
    return body;
  };
  Save(corpus / "ros1_msgs/cloud", with_kind(0, msgs::ros1::Encode(m.cloud)));
  Save(corpus / "ros1_msgs/imu", with_kind(1, msgs::ros1::Encode(m.imu)));
  Save(corpus / "ros1_msgs/pose", with_kind(5, msgs::ros1::EncodePoseStamped(m.pose)));
  Save(corpus / "ros1_msgs/tf", with_kind(8, msgs::EncodeTfMessageRos1({m.pose, m.pose})));
  Save(corpus / "cdr_msgs/cloud", with_kind(0, msgs::cdr::Encode(m.cloud)));
  Save(corpus / "cdr_msgs/imu", with_kind(1, msgs::cdr::Encode(m.imu)));
  Save(corpus / "cdr_msgs/pose", with_kind(5, msgs::cdr::EncodePoseStamped(m.pose)));
  Save(corpus / "cdr_msgs/tf", with_kind(8, msgs::EncodeTfMessageCdr({m.pose, m.pose})));
}

void WriteBagSeeds(const fs::path& corpus) {
  const Messages m;
  const std::pair<Compression, const char*> kinds[] = {
      {Compression::kNone, "none"}, {Compression::kBz2, "bz2"}, {Compression::kLz4, "lz4"}};
  for (const auto& [compression, name] : kinds) {
    const fs::path path = corpus / "rosbag1" / (std::string(name) + ".bag");
    fs::create_directories(path.parent_path());
    Rosbag1Writer bag(path, compression, 512);  // small chunks: several per bag
    const auto cloud =
        bag.AddTopic("/points", "sensor_msgs/PointCloud2", msgs::ros1::KnownMd5("sensor_msgs/PointCloud2"),
                     msgs::ros1::Definition("sensor_msgs/PointCloud2"));
    const auto imu = bag.AddTopic("/imu", "sensor_msgs/Imu", msgs::ros1::KnownMd5("sensor_msgs/Imu"),
                                  msgs::ros1::Definition("sensor_msgs/Imu"));
    for (int i = 0; i < 3; ++i) {
      bag.Write(imu, 1'000'000'000 + i * 10'000'000, msgs::ros1::Encode(m.imu));
      bag.Write(cloud, 1'000'000'000 + i * 100'000'000, msgs::ros1::Encode(m.cloud));
    }
    bag.Close();
  }
  const std::pair<Compression, const char*> mcap_kinds[] = {
      {Compression::kNone, "none"}, {Compression::kLz4, "lz4"}, {Compression::kZstd, "zstd"}};
  for (const auto& [compression, name] : mcap_kinds) {
    for (const bool summary : {true, false}) {
      const fs::path path = corpus / "mcap" / (std::string(name) + (summary ? "" : "_nosummary") + ".mcap");
      fs::create_directories(path.parent_path());
      McapWriter mcap(path, {.compression = compression, .chunk_size_bytes = 512, .write_summary = summary});
      const auto cloud = mcap.AddRos2Topic("/points", "sensor_msgs/msg/PointCloud2");
      const auto imu = mcap.AddRos2Topic("/imu", "sensor_msgs/msg/Imu");
      for (int i = 0; i < 3; ++i) {
        mcap.Write(imu, 1'000'000'000 + i * 10'000'000, msgs::cdr::Encode(m.imu));
        mcap.Write(cloud, 1'000'000'000 + i * 100'000'000, msgs::cdr::Encode(m.cloud));
      }
      mcap.Close();
    }
  }
}

/// Harness records: a kind byte (bit 0 = IMU / position packet) and the payload.
Blob PacketRecords(const fs::path& pcap, std::uint16_t lidar_port, std::uint16_t imu_port, std::size_t count,
                   std::uint8_t first_byte, bool with_first_byte) {
  Blob out;
  if (with_first_byte) out.push_back(first_byte);
  PcapReader reader(pcap);
  std::size_t taken = 0;
  while (taken < count) {
    const auto datagram = reader.Next();
    if (!datagram) break;
    const bool imu = datagram->dst_port == imu_port;
    if (!imu && datagram->dst_port != lidar_port) continue;
    out.push_back(imu ? 1 : 0);
    out.insert(out.end(), datagram->payload.begin(), datagram->payload.end());
    ++taken;
  }
  return out;
}

void WritePacketSeeds(const fs::path& data, const fs::path& corpus) {
  const fs::path velodyne = data / "pcap/velodyne";
  const std::pair<const char*, std::uint8_t> vlp[] = {{"vlp-16-test-90deg-1-50-frames.pcap", 0},
                                                      {"monterey-first-100-packets.pcap", 0}};
  for (const auto& [name, options] : vlp) {
    if (!fs::exists(velodyne / name)) continue;
    for (const std::uint8_t rules : {0, 1}) {
      Save(corpus / "velodyne" / (std::string(name) + std::to_string(rules)),
           PacketRecords(velodyne / name, 2368, 8308, 6, options | rules, true));
    }
  }
  const fs::path ouster = data / "pcap/ouster";
  const char* recordings[] = {"OS-1-32-G_v2.1.1_1024x10", "OS-0-128-U1_v2.3.0_1024x10",
                              "OS-2-32-U0_v2.0.0_1024x10"};
  for (const char* name : recordings) {
    const fs::path pcap = ouster / (std::string(name) + ".pcap");
    if (!fs::exists(pcap)) continue;
    const Blob json = Load(ouster / (std::string(name) + ".json"));
    Blob seed = {static_cast<std::uint8_t>(json.size() & 0xff), static_cast<std::uint8_t>(json.size() >> 8)};
    seed.insert(seed.end(), json.begin(), json.end());
    const Blob packets = PacketRecords(pcap, 7502, 7503, 3, 0, false);
    seed.insert(seed.end(), packets.begin(), packets.end());
    Save(corpus / "ouster_packets" / name, seed);
  }
}

}  // namespace

int pgff::fuzz::MakeSeedsMain(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SHARED_DATA CORPUS\n", argv[0]);
    return 2;
  }
  const fs::path corpus = argv[2];
  WriteMessageSeeds(corpus);
  WriteBagSeeds(corpus);
  WritePacketSeeds(argv[1], corpus);
  return 0;
}

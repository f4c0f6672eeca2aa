// The Ouster SDK's own test digests of the shared pcaps (../shared/data/pcap/ouster/*_digest.json), made by
// ouster-sdk python/ouster/sdk/client/_digest.py (StreamDigest, SDK 0.3):
//   packet_hash: per field, md5 over all lidar packets of packet.header(h) (16 column values: TIMESTAMP
//     u64, ENCODER_COUNT u32, MEASUREMENT_ID u16, STATUS u32, FRAME_ID u16) and packet.field(f) (a
//     pixels x columns_per_packet array, row-major, of the field's storage size);
//   scans: per LidarScan, FRAME_ID as text and md5 of the staggered H x W field images and of the
//     timestamp / status (as u64) and measurement id (u16) rows.
// Matching them proves the packet layout, the bit fields and the column placement of every profile here.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "md5.h"
#include "packets/ouster_decoder.h"
#include "packets/ouster_packet.h"
#include "packets/pcap_reader.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::vector<std::vector<std::uint8_t>> LidarPayloads(const fs::path& pcap, int port) {
  PcapReader reader(pcap);
  std::vector<std::vector<std::uint8_t>> out;
  while (std::optional<UdpDatagram> d = reader.Next())
    if (d->dst_port == port) out.push_back(std::move(d->payload));
  return out;
}

void UpdateSized(test::Md5& md5, std::uint64_t value, int bytes) {
  if (bytes == 1) md5.UpdateValue(static_cast<std::uint8_t>(value));
  if (bytes == 2) md5.UpdateValue(static_cast<std::uint16_t>(value));
  if (bytes == 4) md5.UpdateValue(static_cast<std::uint32_t>(value));
  if (bytes == 8) md5.UpdateValue(value);
}

std::map<std::string, std::string> PacketHashes(const OusterPacketFormat& format,
                                                const std::vector<std::vector<std::uint8_t>>& packets) {
  std::map<std::string, test::Md5> md5;
  for (const auto& packet : packets) {
    for (std::size_t c = 0; c < format.ColumnsPerPacket(); ++c) {
      const OusterColumnHeader h = format.Column(packet, c);
      md5["TIMESTAMP"].UpdateValue(h.timestamp_ns);
      md5["ENCODER_COUNT"].UpdateValue(h.encoder_count);
      md5["MEASUREMENT_ID"].UpdateValue(h.measurement_id);
      md5["STATUS"].UpdateValue(h.status);
      md5["FRAME_ID"].UpdateValue(h.frame_id);
    }
    for (const OusterFieldLayout& f : format.Fields())
      for (std::size_t row = 0; row < format.PixelsPerColumn(); ++row)
        for (std::size_t c = 0; c < format.ColumnsPerPacket(); ++c)
          UpdateSized(md5[f.name], format.Pixel(packet, c, row, f), f.storage_bytes);
  }
  std::map<std::string, std::string> out;
  for (auto& [name, hash] : md5) out[name] = hash.HexDigest();
  return out;
}

// The one scan of these recordings (64 packets = one 1024-column frame), as the SDK's LidarScan holds it.
std::map<std::string, std::string> ScanHashes(const OusterMetadata& m, const OusterPacketFormat& format,
                                              const std::vector<std::vector<std::uint8_t>>& packets) {
  const std::size_t width = static_cast<std::size_t>(m.columns_per_frame), height = format.PixelsPerColumn();
  std::map<std::string, std::vector<std::uint64_t>> images, rows;
  for (const char* name : {"TIMESTAMP", "STATUS", "MEASUREMENT_ID", "ENCODER_COUNT"})
    rows[name].assign(width, 0);
  for (const OusterFieldLayout& f : format.Fields()) images[f.name].assign(width * height, 0);
  for (const auto& packet : packets) {
    for (std::size_t c = 0; c < format.ColumnsPerPacket(); ++c) {
      const OusterColumnHeader h = format.Column(packet, c);
      const std::size_t m_id = h.measurement_id;
      rows["TIMESTAMP"][m_id] = h.timestamp_ns, rows["STATUS"][m_id] = h.status;
      rows["MEASUREMENT_ID"][m_id] = h.measurement_id, rows["ENCODER_COUNT"][m_id] = h.encoder_count;
      for (const OusterFieldLayout& f : format.Fields())
        for (std::size_t row = 0; row < height; ++row)
          images[f.name][row * width + m_id] = format.Pixel(packet, c, row, f);
    }
  }
  std::map<std::string, std::string> out;
  const auto hash = [](const std::vector<std::uint64_t>& values, int bytes) {
    test::Md5 md5;
    for (std::uint64_t v : values) UpdateSized(md5, v, bytes);
    return md5.HexDigest();
  };
  for (const auto& [name, values] : rows)
    out[name] = hash(values, name == std::string("MEASUREMENT_ID") ? 2 : 8);
  for (const OusterFieldLayout& f : format.Fields()) out[f.name] = hash(images[f.name], f.storage_bytes);
  return out;
}

TEST(Md5Test, Rfc1321TestSuite) {
  const auto md5 = [](const std::string& text) {
    test::Md5 h;
    h.Update(text.data(), text.size());
    return h.HexDigest();
  };
  EXPECT_EQ(md5(""), "d41d8cd98f00b204e9800998ecf8427e");
  EXPECT_EQ(md5("abc"), "900150983cd24fb0d6963f7d28e17f72");
  EXPECT_EQ(md5("12345678901234567890123456789012345678901234567890123456789012345678901234567890"),
            "57edf4a22be3c955ac49da2e2107b67a");
}

class OusterDigestTest : public ::testing::TestWithParam<const char*> {};

TEST_P(OusterDigestTest, PacketAndScanFieldsHashLikeTheSdk) {
  const std::string stem = GetParam();
  PGFF_REQUIRE_SHARED_DATA(pcap, "pcap/ouster/" + stem + ".pcap");
  const OusterMetadata metadata = ReadOusterMetadata(fs::path(pcap).replace_extension(".json"));
  const Json digest = Json::parse(std::ifstream(pcap.parent_path() / (stem + "_digest.json")));
  const OusterPacketFormat format(metadata);
  const auto packets = LidarPayloads(pcap, metadata.udp_port_lidar);
  ASSERT_EQ(packets.size(), 64u);

  const auto packet_hashes = PacketHashes(format, packets);
  for (const auto& [name, expected] : digest["packet_hash"].items())
    EXPECT_EQ(packet_hashes.count(name) ? packet_hashes.at(name) : "absent", expected.get<std::string>())
        << "packet field " << name;

  ASSERT_EQ(digest["scans"].size(), 1u);
  const Json& scan = digest["scans"][0];
  const auto scan_hashes = ScanHashes(metadata, format, packets);
  for (const auto& [name, expected] : scan.items()) {
    if (name == "FRAME_ID") continue;
    EXPECT_EQ(scan_hashes.count(name) ? scan_hashes.at(name) : "absent", expected.get<std::string>())
        << "scan field " << name;
  }

  // The decoder cuts the same single frame, under the SDK's frame id.
  OusterDecoder decoder(metadata);
  std::vector<Scan> sweeps;
  ImuSamples imu;
  for (std::size_t i = 0; i < packets.size(); ++i)
    decoder.AddPacket(PacketKind::kLidar, packets[i], 0, "packet " + std::to_string(i), sweeps, imu);
  EXPECT_TRUE(sweeps.empty());
  ASSERT_TRUE(decoder.Finish().has_value());
  ASSERT_EQ(decoder.SweepFrameIds().size(), 1u);
  EXPECT_EQ(std::to_string(decoder.SweepFrameIds()[0]), scan["FRAME_ID"].get<std::string>());
}

INSTANTIATE_TEST_SUITE_P(SharedPcaps, OusterDigestTest,
                         ::testing::Values("OS-1-32-G_v2.1.1_1024x10", "OS-2-32-U0_v2.0.0_1024x10",
                                           "OS-0-128-U1_v2.3.0_1024x10", "OS-2-128-U1_v2.3.0_1024x10",
                                           "OS-0-32-U1_v2.2.0_1024x10"));

}  // namespace
}  // namespace pgff::loaders

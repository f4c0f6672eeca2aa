// Velodyne paths the recordings do not cover, on packets built here with a known geometry: dual returns
// (VLP-16), the HDL-64E upper/lower blocks, calibration parsing errors and bad packets.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "packets/velodyne_calibration.h"
#include "packets/velodyne_decoder.h"
#include "pgff/common/error.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = M_PI / 180.0;
constexpr int kAzimuth90 = 9000;  // x axis in VeloView's frame

struct BlockSpec {
  std::uint16_t flag = kUpperBlockFlag, azimuth = 0, distance = 0;
  std::uint8_t reflectivity = 0;
};

std::vector<std::uint8_t> MakePacket(const std::vector<BlockSpec>& blocks, std::uint8_t mode, std::uint8_t product) {
  std::vector<std::uint8_t> bytes(kVelodyneDataPacketBytes, 0);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    std::uint8_t* block = bytes.data() + 100 * b;
    std::memcpy(block, &blocks[b].flag, 2);
    std::memcpy(block + 2, &blocks[b].azimuth, 2);
    for (int c = 0; c < 32; ++c) {
      std::memcpy(block + 4 + 3 * c, &blocks[b].distance, 2);
      block[6 + 3 * c] = blocks[b].reflectivity;
    }
  }
  bytes[1204] = mode;
  bytes[1205] = product;
  return bytes;
}

Scan DecodeOne(VelodyneDecoder& decoder, const std::vector<std::uint8_t>& packet) {
  std::vector<Scan> sweeps;
  ImuSamples imu;
  decoder.AddPacket(PacketKind::kLidar, packet, 1'000'000'000, "synthetic: packet 0", sweeps, imu);
  EXPECT_TRUE(sweeps.empty());
  std::optional<Scan> scan = decoder.Finish();
  return scan ? *scan : Scan{};
}

// VLP-16 dual mode: block 2k the last return (10 m, reflectivity 10), block 2k+1 the strongest (5 m,
// 100); a firing pair advances 0.4 deg. Channel 0's second return repeats the first (one echo).
std::vector<std::uint8_t> DualVlp16Packet() {
  std::vector<BlockSpec> blocks;
  for (int k = 0; k < 6; ++k) {
    const auto azimuth = static_cast<std::uint16_t>(kAzimuth90 + 40 * k);
    blocks.push_back({kUpperBlockFlag, azimuth, 5000, 10});
    blocks.push_back({kUpperBlockFlag, azimuth, 2500, 100});
  }
  std::vector<std::uint8_t> packet = MakePacket(blocks, 0x39, kProductVlp16);
  for (int k = 0; k < 6; ++k) {  // channel 0 of the second block = the first's
    std::uint8_t* second = packet.data() + 100 * (2 * k + 1);
    second[4] = 5000 & 0xFF, second[5] = 5000 >> 8, second[6] = 10;
  }
  return packet;
}

Scan DecodeDual(VelodyneReturns returns) {
  VelodyneDecoderOptions options;
  options.returns = returns;
  VelodyneDecoder decoder(std::nullopt, options);
  return DecodeOne(decoder, DualVlp16Packet());
}

TEST(VelodyneSyntheticTest, DualReturnsKeepBothOrTheSelectedOne) {
  const Scan all = DecodeDual(VelodyneReturns::kAll);
  EXPECT_EQ(all.Size(), 6u * (32 + 31));  // the repeated single echo is kept once
  const Scan strongest = DecodeDual(VelodyneReturns::kStrongest);
  const Scan last = DecodeDual(VelodyneReturns::kLast);
  ASSERT_EQ(strongest.Size(), 6u * 32);
  ASSERT_EQ(last.Size(), 6u * 32);
  for (std::size_t i = 0; i < last.Size(); ++i) {
    EXPECT_NEAR(last.points_lidar[i].norm(), 10.0f, 1e-4f) << i;
    EXPECT_EQ(last.intensity[i], 10.0f);
    const bool single_echo = i % 32 == 0;
    EXPECT_NEAR(strongest.points_lidar[i].norm(), single_echo ? 10.0f : 5.0f, 1e-4f) << i;
  }
  // Laser 0 (-15 deg) of the first firing at azimuth 90 deg: on the x axis.
  EXPECT_NEAR(last.points_lidar[0].x(), 10.0 * std::cos(15 * kDeg), 1e-5);
  EXPECT_NEAR(last.points_lidar[0].y(), 0.0, 1e-5);
  EXPECT_NEAR(last.points_lidar[0].z(), -10.0 * std::sin(15 * kDeg), 1e-5);
  // Dual timing: the six pairs are six firings of 110.592 us; the last channel fires 55.296 + 15 x 2.304 us
  // into the last one.
  EXPECT_NEAR(last.duration_s, (5 * 110.592 + 55.296 + 15 * 2.304) * 1e-6, 2e-9);
  EXPECT_NEAR(last.time_offset_s[32], 110.592e-6, 1e-9);  // the second pair's first point
}

VelodyneCalibration Hdl64Calibration() {
  VelodyneCalibration calibration;
  calibration.lasers.resize(64);
  for (int i = 0; i < 64; ++i) calibration.lasers[i].vert_correction_rad = (-24.0 + 0.5 * i) * kDeg;
  calibration.lasers[35].vert_offset_correction_m = 0.2;
  calibration.lasers[35].horiz_offset_correction_m = 0.1;
  calibration.source = "synthetic HDL-64E";
  return calibration;
}

TEST(VelodyneSyntheticTest, Hdl64eUpperAndLowerBlocksUseTheirLasersAndTiming) {
  std::vector<BlockSpec> blocks;
  for (int k = 0; k < 6; ++k) {
    const auto azimuth = static_cast<std::uint16_t>(kAzimuth90 + 20 * k);
    blocks.push_back({kUpperBlockFlag, azimuth, 5000, 7});
    blocks.push_back({kLowerBlockFlag, azimuth, 5000, 9});
  }
  VelodyneDecoder decoder(Hdl64Calibration(), {});
  const Scan scan = DecodeOne(decoder, MakePacket(blocks, 0, 0));
  EXPECT_EQ(decoder.Model(), "HDL-64E");
  ASSERT_EQ(scan.Size(), 12u * 32);
  EXPECT_EQ(scan.ring[32 + 3], 35);  // lower block, channel 3
  // Laser 35 at azimuth 90 deg, 10 m: xy = d cos e - vo sin e along x, the horizontal offset along y.
  const double e = (-24.0 + 0.5 * 35) * kDeg;
  EXPECT_NEAR(scan.points_lidar[35].x(), 10.0 * std::cos(e) - 0.2 * std::sin(e), 1e-5);
  EXPECT_NEAR(scan.points_lidar[35].y(), 0.1, 1e-5);
  EXPECT_NEAR(scan.points_lidar[35].z(), 10.0 * std::sin(e) + 0.2, 1e-5);
  // The stamp is the last firing: block 0 channel 0 fires 5 x 48 + 6 + 7 x 6 = 288 us before it, block 11
  // channel 31 2.34 us before it.
  EXPECT_NEAR(scan.duration_s, (288.0 - 2.34) * 1e-6, 2e-9);
  EXPECT_EQ(scan.start_stamp_ns, 1'000'000'000 - 288'000);
  EXPECT_FLOAT_EQ(scan.time_offset_s[0], 0.0f);
  EXPECT_FLOAT_EQ(scan.time_offset_s[32], 0.0f);  // the lower bank fires with the upper
}

TEST(VelodyneSyntheticTest, Hdl64eWithoutCalibrationIsAnInputError) {
  std::vector<BlockSpec> blocks(12, {kLowerBlockFlag, 100, 5000, 1});
  VelodyneDecoder decoder(std::nullopt, {});
  std::vector<Scan> sweeps;
  ImuSamples imu;
  EXPECT_THAT([&] { decoder.AddPacket(PacketKind::kLidar, MakePacket(blocks, 0, 0), 0, "x.pcap: packet 3", sweeps, imu); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("HDL-64E")));
}

TEST(VelodyneSyntheticTest, BadPacketsAreInputErrorsNamingThePacket) {
  VelodyneDecoder decoder(std::nullopt, {});
  std::vector<Scan> sweeps;
  ImuSamples imu;
  std::vector<std::uint8_t> packet = DualVlp16Packet();
  packet.pop_back();
  EXPECT_THAT([&] { decoder.AddPacket(PacketKind::kLidar, packet, 0, "x.pcap: packet 7", sweeps, imu); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("packet 7"), HasSubstr("1206"))));
  packet = DualVlp16Packet();
  packet[100 * 5 + 1] = 0xAA;  // block 5's flag
  EXPECT_THAT([&] { decoder.AddPacket(PacketKind::kLidar, packet, 0, "x.pcap: packet 8", sweeps, imu); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("packet 8"), HasSubstr("block 5"))));
  EXPECT_THAT([&] { decoder.AddPacket(PacketKind::kImu, std::vector<std::uint8_t>(100), 0, "x.pcap: packet 9", sweeps, imu); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("packet 9"), HasSubstr("512"))));
}

TEST(VelodyneCalibrationTest, RosYamlAndVeloViewXmlGiveTheManualsAngles) {
  PGFF_REQUIRE_SHARED_DATA(vlp32, "bags/ros2_velodyne/calibration/VLP32.yaml");
  PGFF_REQUIRE_SHARED_DATA(vlp16, "bags/ros2_velodyne/calibration/VLP16.yaml");
  PGFF_REQUIRE_SHARED_DATA(xml, "pcap/velodyne/VLP-16.xml");
  const VelodyneCalibration yaml32 = ReadVelodyneCalibration(vlp32);
  const VelodyneCalibration table32 = DefaultVelodyneCalibration(VelodyneModel::kVlp32c);
  ASSERT_EQ(yaml32.NumLasers(), 32u);
  EXPECT_DOUBLE_EQ(yaml32.distance_resolution_m, 0.004);
  for (std::size_t i = 0; i < 32; ++i) {
    EXPECT_NEAR(yaml32.lasers[i].vert_correction_rad, table32.lasers[i].vert_correction_rad, 1e-5) << i;
    EXPECT_NEAR(yaml32.lasers[i].rot_correction_rad, table32.lasers[i].rot_correction_rad, 1e-5) << i;
  }
  const VelodyneCalibration yaml16 = ReadVelodyneCalibration(vlp16);
  const VelodyneCalibration xml16 = ReadVelodyneCalibration(xml);
  EXPECT_EQ(yaml16.model, VelodyneModel::kVlp16);
  EXPECT_EQ(xml16.model, VelodyneModel::kVlp16);
  ASSERT_EQ(xml16.NumLasers(), 16u);
  EXPECT_DOUBLE_EQ(xml16.distance_resolution_m, 0.002);  // distLSB_ 0.2 cm
  for (std::size_t i = 0; i < 16; ++i)
    EXPECT_NEAR(xml16.lasers[i].vert_correction_rad, yaml16.lasers[i].vert_correction_rad, 1e-9) << i;
  EXPECT_NEAR(xml16.lasers[1].vert_correction_rad, 1.0 * kDeg, 1e-12);
}

TEST(VelodyneCalibrationTest, MalformedFilesNameTheElement) {
  EXPECT_THAT([] { ParseVelodyneXml("<DB><distLSB_>0.2</distLSB_></DB>", "a.xml"); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("a.xml"), HasSubstr("enabled_"))));
  const std::string xml =
      "<DB><enabled_><item>1</item></enabled_><points_><item><px><id_>0</id_><rotCorrection_>x</rotCorrection_>"
      "</px></item></points_><minIntensity_></minIntensity_><maxIntensity_></maxIntensity_></DB>";
  EXPECT_THAT([&] { ParseVelodyneXml(xml, "b.xml"); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("b.xml"), HasSubstr("rotCorrection_"))));
  EXPECT_THAT([] { ParseVelodyneYaml("lasers:\n - {laser_id: 0, rot_correction: 0.1}\n", "c.yaml"); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("c.yaml"), HasSubstr("vert_correction"))));
  EXPECT_THAT([] { DefaultVelodyneCalibration(VelodyneModel::kHdl64e); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("HDL-64E")));
}

// Found by fuzz_velodyne_calibration (2026-12-24): an intensity bound of 3.3e58 was cast to int (undefined
// behaviour); the 8-bit bounds are now checked.
TEST(VelodyneCalibrationTest, IntensityBoundsOutside0To255AreInputErrors) {
  std::string px = "<px><id_>0</id_>";
  for (const char* tag : {"rotCorrection_", "vertCorrection_", "distCorrection_", "distCorrectionX_",
                          "distCorrectionY_", "vertOffsetCorrection_", "horizOffsetCorrection_", "focalDistance_",
                          "focalSlope_"})
    px += fmt::format("<{0}>0</{0}>", tag);
  px += "</px>";
  const auto xml = [&](const std::string& min_intensity) {
    return "<DB><enabled_><item>1</item></enabled_><points_><item>" + px + "</item></points_><minIntensity_><item>" +
           min_intensity + "</item></minIntensity_><maxIntensity_><item>255</item></maxIntensity_></DB>";
  };
  EXPECT_EQ(ParseVelodyneXml(xml("7"), "ok.xml").lasers.at(0).min_intensity, 7);
  EXPECT_THAT([&] { ParseVelodyneXml(xml("3.3e58"), "d.xml"); },
              ::testing::ThrowsMessage<InputError>(
                  AllOf(HasSubstr("d.xml"), HasSubstr("minIntensity_"), HasSubstr("outside 0-255"))));
  EXPECT_THAT(
      [] {
        ParseVelodyneYaml("lasers:\n - {laser_id: 0, rot_correction: 0, vert_correction: 0, max_intensity: 1e300}\n",
                          "e.yaml");
      },
      ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("e.yaml"), HasSubstr("max_intensity"))));
}

}  // namespace
}  // namespace pgff::loaders

// Ouster metadata, decoder and pcap source: the metadata layouts and their errors, the SDK point model on
// a hand-built packet, and the shared recordings (point counts per frame from an independent count of the
// non-zero ranges, the IMU at rest, the extrinsic from the metadata numbers).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "packets/ouster_decoder.h"
#include "packets/ouster_pcap_source.h"
#include "packets/pcap_reader.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using ::testing::HasSubstr;

constexpr double kGravityMps2 = 9.80665;

// Nested (fw 2.x/3.x) metadata of a small RNG19 sensor: 4 beams, 8 columns, 2 columns per packet, the
// beam origin 10 mm out along x.
Json SmallMetadata() {
  return Json{
      {"sensor_info", {{"prod_line", "OS-1-4-TEST"}, {"initialization_id", 77}, {"image_rev", "test"}}},
      {"config_params", {{"lidar_mode", "8x10"}, {"udp_port_lidar", 7502}, {"udp_port_imu", 7503}}},
      {"lidar_data_format",
       {{"columns_per_frame", 8},
        {"pixels_per_column", 4},
        {"columns_per_packet", 2},
        {"column_window", {0, 7}},
        {"pixel_shift_by_row", {0, 0, 0, 0}},
        {"udp_profile_lidar", "RNG19_RFL8_SIG16_NIR16"},
        {"udp_profile_imu", "LEGACY"}}},
      {"beam_intrinsics",
       {{"beam_altitude_angles", {0.0, 30.0, 0.0, 0.0}},
        {"beam_azimuth_angles", {0.0, 0.0, 0.0, 90.0}},
        {"lidar_origin_to_beam_origin_mm", 10.0},
        {"beam_to_lidar_transform", {1, 0, 0, 10, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}}},
      {"lidar_intrinsics",
       {{"lidar_to_sensor_transform", {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1}}}},
      {"imu_intrinsics",
       {{"imu_to_sensor_transform", {1, 0, 0, 6.253, 0, 1, 0, -11.775, 0, 0, 1, 7.645, 0, 0, 0, 1}}}},
  };
}

struct TestColumn {
  std::uint64_t timestamp_ns;
  std::uint16_t measurement_id;
  bool valid;
  std::uint32_t range_mm[4];
};

template <typename T>
void Put(std::vector<std::uint8_t>& bytes, std::size_t at, T value) {
  std::memcpy(bytes.data() + at, &value, sizeof(T));
}

// An RNG19_RFL8_SIG16_NIR16 packet of SmallMetadata(): signal = 100 + row.
std::vector<std::uint8_t> SmallPacket(std::uint16_t frame_id, const TestColumn (&columns)[2]) {
  constexpr std::size_t kColumnBytes = 12 + 4 * 12;
  std::vector<std::uint8_t> p(32 + 2 * kColumnBytes + 32, 0);
  Put<std::uint16_t>(p, 0, 1);  // packet type: lidar
  Put<std::uint16_t>(p, 2, frame_id);
  Put<std::uint32_t>(p, 4, 77);  // init id (24 bits)
  for (std::size_t c = 0; c < 2; ++c) {
    const std::size_t col = 32 + c * kColumnBytes;
    Put(p, col, columns[c].timestamp_ns);
    Put(p, col + 8, columns[c].measurement_id);
    Put<std::uint16_t>(p, col + 10, columns[c].valid ? 1 : 0);
    for (std::size_t row = 0; row < 4; ++row) {
      Put<std::uint32_t>(p, col + 12 + row * 12,
                         columns[c].range_mm[row] | (0x1fu << 19));  // flags must not leak
      Put<std::uint16_t>(p, col + 12 + row * 12 + 6, static_cast<std::uint16_t>(100 + row));
    }
  }
  return p;
}

TEST(OusterDecoderTest, PointsFollowTheSdkBeamModelInTheLidarFrame) {
  OusterDecoder decoder(SmallMetadata().dump(), "metadata topic");
  std::vector<Scan> sweeps;
  ImuSamples imu;
  const TestColumn first[2] = {{1'000'000'000, 0, true, {1000, 2000, 0, 4000}},
                               {1'000'050'000, 2, true, {0, 0, 3000, 0}}};
  const TestColumn invalid[2] = {{1'000'100'000, 4, false, {5000, 5000, 5000, 5000}},
                                 {1'000'150'000, 6, true, {0, 0, 0, 0}}};
  decoder.AddPacket(PacketKind::kLidar, SmallPacket(7, first), 5'000'000'000, "packet 0", sweeps, imu);
  decoder.AddPacket(PacketKind::kLidar, SmallPacket(7, invalid), 5'000'100'000, "packet 1", sweeps, imu);
  EXPECT_TRUE(sweeps.empty());
  decoder.AddPacket(PacketKind::kLidar, SmallPacket(8, first), 5'100'000'000, "packet 2", sweeps, imu);
  ASSERT_EQ(sweeps.size(), 1u);  // frame 7 closed by frame 8's packet
  const Scan& scan = sweeps[0];
  ASSERT_EQ(scan.Size(), 4u);  // zero ranges and the invalid column dropped
  ASSERT_EQ(scan.CheckConsistent(), "");
  const double c30 = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
  // point = (range - n) d + b_x (cos theta_e, sin theta_e, 0), n = b_x = 10 mm.
  const Eigen::Vector3d expected[4] = {{1.0, 0.0, 0.0},
                                       {(1990 * c30 + 10) * 1e-3, 0.0, 1990 * s30 * 1e-3},
                                       {0.010, -3.990, 0.0},  // azimuth +90 deg: a quarter turn clockwise
                                       {0.0, -3.0, 0.0}};     // measurement id 2 of 8: theta_e = 3 pi / 2
  const std::uint16_t rings[4] = {0, 1, 3, 2};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT((scan.points_lidar[i].cast<double>() - expected[i]).norm(), 2e-6) << "point " << i;
    EXPECT_EQ(scan.ring[i], rings[i]);
    EXPECT_EQ(scan.intensity[i], 100.0f + rings[i]);  // SIGNAL
  }
  EXPECT_EQ(scan.time_offset_s[2], 0.0f);
  EXPECT_NEAR(scan.time_offset_s[3], 50e-6, 1e-9);
  EXPECT_EQ(scan.start_stamp_ns, 5'000'000'000);  // sensor clock + (host - sensor) of the first packet
  EXPECT_NEAR(scan.duration_s, 50e-6, 1e-9);
  EXPECT_EQ(decoder.SweepFrameIds(), std::vector<std::uint32_t>{7});
  EXPECT_THAT(decoder.Warnings(), ::testing::Contains(HasSubstr("1 columns marked invalid")));
}

TEST(OusterDecoderTest, PacketOfTheWrongSizeNamesThePacketAndTheExpectedSize) {
  OusterDecoder decoder(SmallMetadata().dump(), "metadata topic");
  std::vector<Scan> sweeps;
  ImuSamples imu;
  const std::vector<std::uint8_t> short_packet(100, 0);
  try {
    decoder.AddPacket(PacketKind::kLidar, short_packet, 0, "bag.bag: message 12", sweeps, imu);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bag.bag: message 12"));
    EXPECT_THAT(e.what(), HasSubstr("100 bytes"));
    EXPECT_THAT(e.what(), HasSubstr("RNG19_RFL8_SIG16_NIR16"));
    EXPECT_THAT(e.what(), HasSubstr("184 bytes"));  // 32 + 2 x (12 + 4 x 12) + 32
  }
  EXPECT_THROW(decoder.AddPacket(PacketKind::kImu, short_packet, 0, "imu", sweeps, imu), InputError);
}

TEST(OusterDecoderTest, RosPacketBufferOneBytePastThePacketDecodesAsThePacket) {
  OusterDecoder decoder(SmallMetadata().dump(), "metadata topic");
  std::vector<Scan> sweeps;
  ImuSamples imu;
  const TestColumn columns[2] = {{10, 0, true, {1000, 0, 0, 0}}, {20, 1, true, {0, 0, 0, 0}}};
  std::vector<std::uint8_t> buffer = SmallPacket(3, columns);
  buffer.push_back(0xde);
  decoder.AddPacket(PacketKind::kLidar, buffer, 0, "message 0", sweeps, imu);
  std::vector<std::uint8_t> imu_buffer(49, 0);
  const float one_g_z[3] = {0.0f, 0.0f, 1.0f}, ninety_dps_x[3] = {90.0f, 0.0f, 0.0f};
  std::memcpy(imu_buffer.data() + 24, one_g_z, sizeof one_g_z);
  std::memcpy(imu_buffer.data() + 36, ninety_dps_x, sizeof ninety_dps_x);
  decoder.AddPacket(PacketKind::kImu, imu_buffer, 0, "message 1", sweeps, imu);
  const std::optional<Scan> scan = decoder.Finish();
  ASSERT_TRUE(scan.has_value());
  EXPECT_EQ(scan->Size(), 1u);
  ASSERT_EQ(imu.size(), 1u);
  EXPECT_EQ(imu[0].accel_mps2, Eigen::Vector3d(0, 0, kGravityMps2));  // LEGACY g -> m/s^2
  EXPECT_NEAR(imu[0].gyro_rad_s.x(), M_PI / 2, 1e-12);                // deg/s -> rad/s
}

TEST(OusterDecoderTest, RepeatedPacketsOfOneFrameAreCutAtOneFrameOfPoints) {
  OusterDecoder decoder(SmallMetadata().dump(), "metadata topic");
  std::vector<Scan> sweeps;
  ImuSamples imu;
  const TestColumn columns[2] = {{10, 0, true, {1000, 1000, 1000, 0}}, {20, 2, true, {0, 0, 0, 0}}};
  for (int i = 0; i < 11; ++i)  // 3 points each; the frame holds 4 x 8 = 32
    decoder.AddPacket(PacketKind::kLidar, SmallPacket(5, columns), 0, "packet", sweeps, imu);
  ASSERT_EQ(sweeps.size(), 1u);
  EXPECT_EQ(sweeps[0].Size(), 33u);
  EXPECT_THAT(decoder.Warnings(), ::testing::Contains(HasSubstr("1 sweeps cut short")));
}

TEST(OusterDecoderTest, MeasurementIdBeyondTheFrameIsAnInputError) {
  OusterDecoder decoder(SmallMetadata().dump(), "metadata topic");
  std::vector<Scan> sweeps;
  ImuSamples imu;
  const TestColumn bad[2] = {{1, 0, true, {1000, 0, 0, 0}}, {2, 8, true, {1000, 0, 0, 0}}};
  try {
    decoder.AddPacket(PacketKind::kLidar, SmallPacket(1, bad), 0, "packet 3", sweeps, imu);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("packet 3: column 1 has measurement id 8"));
  }
}

TEST(OusterDecoderTest, RandomBytesOfThePacketSizeDecodeOrThrowInputError) {
  for (const char* profile : {"RNG19_RFL8_SIG16_NIR16", "RNG19_RFL8_SIG16_NIR16_DUAL", "RNG15_RFL8_NIR8",
                              "LEGACY", "FUSA_RNG15_RFL8_NIR8_DUAL", "FIVE_WORD_PIXEL"}) {
    Json metadata = SmallMetadata();
    metadata["lidar_data_format"]["udp_profile_lidar"] = profile;
    OusterDecoder decoder(metadata.dump(), "metadata topic");
    std::mt19937 rng(42);
    std::vector<Scan> sweeps;
    ImuSamples imu;
    std::size_t rejected = 0;
    for (int i = 0; i < 200; ++i) {
      std::vector<std::uint8_t> packet(decoder.Format().LidarPacketBytes());
      for (std::uint8_t& b : packet) b = static_cast<std::uint8_t>(rng());
      try {
        decoder.AddPacket(PacketKind::kLidar, packet, i, "fuzz", sweeps, imu);
      } catch (const InputError&) {
        ++rejected;  // a measurement id beyond the 8 columns: most random packets
      }
    }
    if (std::string(profile) != "LEGACY") {  // LEGACY: random status words are never 0xffffffff, all dropped
      EXPECT_GT(rejected, 0u) << profile;
    }
    for (const Scan& s : sweeps) EXPECT_EQ(s.CheckConsistent(), "") << profile;
  }
}

// Found by fuzz/ouster_packets_fuzzer.cc: a sensor timestamp near 2^63 ns overflowed int64 when put on the
// host clock (UBSan: signed overflow in ouster_decoder.cc) instead of being refused.
TEST(OusterDecoderTest, SensorTimestampBeyondAnyClockIsAnInputError) {
  OusterDecoder decoder(SmallMetadata().dump(), "metadata topic");
  std::vector<Scan> sweeps;
  ImuSamples imu;
  const std::uint64_t huge_ns = 7'854'296'442'066'698'362;  // the fuzzer's value
  const TestColumn columns[2] = {{huge_ns, 0, true, {1000, 0, 0, 0}}, {huge_ns, 1, true, {1000, 0, 0, 0}}};
  try {
    decoder.AddPacket(PacketKind::kLidar, SmallPacket(1, columns), 1'599'996'422'867'393'380, "packet 4", sweeps,
                      imu);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("packet 4: sensor timestamp 7854296442066698362 ns"));
  }
}

// Found by fuzz_ouster_packets (second round): a column-0 stamp above 2^63 ns, negative as int64, overflowed
// the sensor-to-host offset before the column checks ran (UBSan: signed overflow in AnchorClock).
TEST(OusterDecoderTest, AStampAbove2To63NsAnchoringTheClockIsAnInputError) {
  OusterDecoder decoder(SmallMetadata().dump(), "metadata topic");
  std::vector<Scan> sweeps;
  ImuSamples imu;
  const std::uint64_t huge_ns = 9'752'071'352'667'340'800ULL;  // -8694672721042210816 as int64
  const TestColumn columns[2] = {{huge_ns, 0, true, {1000, 0, 0, 0}}, {huge_ns, 1, true, {1000, 0, 0, 0}}};
  EXPECT_THAT([&] { decoder.AddPacket(PacketKind::kLidar, SmallPacket(1, columns), 1'600'000'000'001'000'000,
                                      "packet 9", sweeps, imu); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("packet 9: sensor timestamp 9752071352667340800 ns")));
}

// Found by fuzz/ouster_metadata_fuzzer.cc: a number beyond a double ("0.0090996e8969", from the fuzzer's
// input) made nlohmann's parser throw out_of_range, which escaped as an uncaught exception.
TEST(OusterMetadataTest, NumberBeyondADoubleIsAnInputErrorNamingTheSource) {
  const std::string text = R"({"beam_intrinsics": {"beam_altitude_angles": [45.1, 0.0090996e8969]}})";
  EXPECT_THAT([&] { ParseOusterMetadata(text, "m.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("m.json: Ouster metadata is not valid JSON")));
}

TEST(OusterMetadataTest, MissingWrongTypedAndUnknownKeysNameTheSourceAndTheKey) {
  Json missing = SmallMetadata();
  missing["lidar_data_format"].erase("pixels_per_column");
  EXPECT_THAT([&] { ParseOusterMetadata(missing.dump(), "metadata topic"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(
                  "metadata topic: Ouster metadata key 'lidar_data_format.pixels_per_column': missing")));
  Json wrong_type = SmallMetadata();
  wrong_type["lidar_data_format"]["columns_per_frame"] = "8";
  EXPECT_THAT([&] { ParseOusterMetadata(wrong_type.dump(), "m.json"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("'lidar_data_format.columns_per_frame': expected an integer")));
  Json unknown = SmallMetadata();
  unknown["lidar_data_format"]["udp_profile_lidar"] = "RNG99_FUTURE";
  EXPECT_THAT(
      [&] { ParseOusterMetadata(unknown.dump(), "m.json"); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("udp_profile_lidar': unknown profile 'RNG99_FUTURE'")));
  Json too_few_beams = SmallMetadata();
  too_few_beams["beam_intrinsics"]["beam_altitude_angles"] = {1.0, 2.0};
  EXPECT_THAT([&] { ParseOusterMetadata(too_few_beams.dump(), "m.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("2 values for 4 pixels per column")));
  EXPECT_THROW(ParseOusterMetadata("{not json", "m.json"), InputError);
}

TEST(OusterMetadataTest, FlatLayoutOfFirmware2) {
  PGFF_REQUIRE_SHARED_DATA(path, "pcap/ouster/OS-2-32-U0_v2.0.0_1024x10.json");
  const OusterMetadata m = ReadOusterMetadata(path);
  EXPECT_FALSE(m.nested_layout);
  EXPECT_EQ(m.prod_line, "OS-2-32-U0");
  EXPECT_EQ(m.firmware, "v2.0.0-rc.2");
  EXPECT_EQ(m.lidar_profile, OusterLidarProfile::kLegacy);  // no udp_profile_lidar before fw 2.2
  EXPECT_EQ(m.pixels_per_column, 32);
  EXPECT_EQ(m.columns_per_frame, 1024);
  EXPECT_EQ(m.beam_altitude_deg.front(), 10.87);
  EXPECT_EQ(m.beam_azimuth_deg.back(), -2.1);
  EXPECT_EQ(m.lidar_origin_to_beam_origin_mm, 13.762);
  EXPECT_EQ(m.T_lidar_beam_mm(0, 3), 13.762);  // the flat layout's beam origin on the lidar x axis
  EXPECT_EQ(m.T_sensor_lidar_mm(2, 3), 74.296);
  EXPECT_EQ(m.T_sensor_lidar_mm(0, 0), -1.0);
  EXPECT_TRUE(m.defaults_used.empty());
}

TEST(OusterMetadataTest, NestedLayoutOfFirmware3WithTheFusaProfile) {
  PGFF_REQUIRE_SHARED_DATA(path, "pcap/ouster/OS-1-128_767798045_1024x10_20230712_120049.json");
  const OusterMetadata m = ReadOusterMetadata(path);
  EXPECT_TRUE(m.nested_layout);
  EXPECT_EQ(m.prod_line, "OS-1-128");
  EXPECT_EQ(m.lidar_profile, OusterLidarProfile::kFusaRng15Rfl8Nir8Dual);
  EXPECT_EQ(m.header_type, OusterHeaderType::kFusa);
  EXPECT_EQ(m.initialization_id, 390076u);
  EXPECT_EQ(m.T_lidar_beam_mm(0, 3), 16.721);
  EXPECT_EQ(m.T_sensor_imu_mm.col(3).head<3>(), Eigen::Vector3d(-2.441, -9.725, 7.533));
  EXPECT_EQ(m.T_sensor_lidar_mm(2, 3), 38.195);
  EXPECT_EQ(m.pixel_shift_by_row[0], 12);
  EXPECT_EQ(OusterPacketFormat(m).LidarPacketBytes(), 16640u);
}

TEST(OusterMetadataTest, ZoneMonitoringRecordingWithTheAccel32Gyro32NmeaImuProfile) {
  PGFF_REQUIRE_SHARED_DATA(path, "pcap/ouster/imu_zm_no_lidar_0.json");
  const OusterMetadata m = ReadOusterMetadata(path);
  EXPECT_EQ(m.lidar_profile, OusterLidarProfile::kRng19Rfl8Sig16Nir16Zone16);
  EXPECT_EQ(m.imu_profile, OusterImuProfile::kAccel32Gyro32Nmea);
  EXPECT_EQ(m.imu_measurements_per_packet, 8);
  EXPECT_EQ(m.columns_per_frame, 2048);
  EXPECT_EQ(m.udp_port_imu, 7513);
  EXPECT_EQ(OusterPacketFormat(m).ImuPacketBytes(), 452u);  // 32 + 100 + 8 x 36 + 32, as recorded
}

TEST(OusterDecoderTest, ExtrinsicIsImuToSensorInverseTimesLidarToSensorInMetres) {
  PGFF_REQUIRE_SHARED_DATA(path, "pcap/ouster/OS-0-128-U1_v2.3.0_1024x10.json");
  const OusterDecoder decoder(ReadOusterMetadata(path));
  const Eigen::Isometry3d T_imu_lidar = *decoder.ExtrinsicImuLidar();
  // lidar_to_sensor = Rz(pi) + (0, 0, 36.18) mm; imu_to_sensor = I + (6.253, -11.775, 7.645) mm.
  EXPECT_TRUE(T_imu_lidar.linear().isApprox(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));
  EXPECT_LT((T_imu_lidar.translation() - Eigen::Vector3d(-0.006253, 0.011775, 0.036180 - 0.007645)).norm(),
            1e-12);
  EXPECT_EQ(decoder.Model(), "OS-0-128");
}

}  // namespace
}  // namespace pgff::loaders

// The Velodyne decoder's nebula rules on hand-built VLP-16 packets: the point against VeloView's, the
// channel, the fields, and the sweep cut at the phase with the points carried into the next sweep.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "packets/velodyne_calibration.h"
#include "packets/velodyne_decoder.h"

namespace pgff::loaders {
namespace {

constexpr double kXyzToleranceM = 1e-5;  // float tables against VeloView's double geometry at 5 m

// A single-return (strongest) VLP-16 data packet whose block b has azimuth (first + 20 b) mod 36000 and
// one return: laser `dsr` of the first firing at `raw_distance` (2 mm units), reflectivity 77.
std::array<std::uint8_t, kVelodyneDataPacketBytes> Vlp16Packet(int first_azimuth, int dsr,
                                                               std::uint16_t raw_distance) {
  std::array<std::uint8_t, kVelodyneDataPacketBytes> bytes{};
  for (int b = 0; b < kVelodyneBlocks; ++b) {
    std::uint8_t* block = bytes.data() + 100 * b;
    const int azimuth = (first_azimuth + 20 * b) % kAzimuthUnitsPerTurn;
    block[0] = 0xFF, block[1] = 0xEE, block[2] = azimuth & 0xFF, block[3] = azimuth >> 8;
    block[4 + 3 * dsr] = raw_distance & 0xFF, block[5 + 3 * dsr] = raw_distance >> 8, block[6 + 3 * dsr] = 77;
  }
  bytes[1204] = 0x37, bytes[1205] = kProductVlp16;
  return bytes;
}

std::vector<Scan> Feed(VelodyneDecoder& decoder,
                       const std::array<std::uint8_t, kVelodyneDataPacketBytes>& packet, TimeNs stamp_ns) {
  std::vector<Scan> sweeps;
  ImuSamples imu;
  decoder.AddPacket(PacketKind::kLidar, ByteSpan(packet.data(), packet.size()), stamp_ns, "synthetic", sweeps,
                    imu);
  return sweeps;
}

VelodyneDecoderOptions NebulaVlp16Options() {
  VelodyneDecoderOptions options;
  options.rules = VelodyneRules::kNebula;  // nebula's defaults: phase 0, cloud 0..359 degrees
  options.min_range_m = 0.3;
  options.max_range_m = 300.0;
  return options;
}

// Laser 1 (+1 degree) of block 0's first firing: both rules put it at the block's azimuth, so nebula's
// point is VeloView's turned into the ROS frame (x = VeloView y, y = -VeloView x); nebula's channel is
// the laser's rank by elevation (8), VeloView's ring the laser id (1).
TEST(NebulaRulesTest, Vlp16PointIsTheVeloViewPointInTheRosFrame) {
  const auto packet = Vlp16Packet(1000, 1, 2500);
  VelodyneDecoderOptions veloview_options;
  VelodyneDecoder veloview(DefaultVelodyneCalibration(VelodyneModel::kVlp16), veloview_options);
  VelodyneDecoder nebula(DefaultVelodyneCalibration(VelodyneModel::kVlp16), NebulaVlp16Options());
  EXPECT_TRUE(Feed(veloview, packet, 1'000'000'000).empty());
  EXPECT_TRUE(Feed(nebula, packet, 1'000'000'000).empty());
  const std::optional<Scan> a = veloview.Finish(), b = nebula.Finish();
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->Size(), 12u);
  ASSERT_EQ(b->Size(), 12u);
  const Eigen::Vector3f& velo = a->points_lidar[0];
  EXPECT_LT((b->points_lidar[0] - Eigen::Vector3f(velo.y(), -velo.x(), velo.z())).norm(), kXyzToleranceM);
  EXPECT_NEAR(b->points_lidar[0].norm(), 5.0, 1e-6);
  EXPECT_EQ(a->ring[0], 1);
  EXPECT_EQ(b->ring[0], 8);
  EXPECT_EQ(b->intensity[0], 77.0f);
  const std::vector<NebulaPointFields> fields = nebula.TakeNebulaFields();
  ASSERT_EQ(fields.size(), 1u);
  EXPECT_EQ(fields[0].return_type[0], 3);  // STRONGEST
  EXPECT_NEAR(fields[0].azimuth_rad[0], 10.0 * M_PI / 180.0, 1e-6);
  EXPECT_NEAR(fields[0].elevation[0], std::sin(M_PI / 180.0), 1e-7);
  // Laser 1 fires 2.304 us into the packet, and in block 1 two firing sequences (2 x 55.296 us) later
  // (nebula's table); block 1's azimuth is 10.20 degrees.
  EXPECT_EQ(fields[0].time_stamp_ns[0], 2304u);
  EXPECT_EQ(fields[0].time_stamp_ns[1], 112896u);
  EXPECT_NEAR(fields[0].azimuth_rad[1], 10.2 * M_PI / 180.0, 1e-6);
}

// Packets at 354.00, 356.40, 358.80 (ending at 1.00 degree) and 1.20 degrees: the third passes the
// phase, so the sweep ends with it; its blocks past 0 degrees (6, at 0.00..1.00) start the next sweep,
// stamped with that packet, and its blocks above the 359 degree cloud limit are dropped.
TEST(NebulaRulesTest, SweepEndsAtThePacketPassingThePhaseAndCarriesWhatLiesPast) {
  VelodyneDecoder decoder(DefaultVelodyneCalibration(VelodyneModel::kVlp16), NebulaVlp16Options());
  const TimeNs packet_period_ns = 1'327'104;
  const int first_azimuths[4] = {35400, 35640, 35880, 120};
  std::vector<Scan> sweeps;
  for (int p = 0; p < 4; ++p) {
    std::vector<Scan> done =
        Feed(decoder, Vlp16Packet(first_azimuths[p], 0, 1000), 5'000'000'000 + p * packet_period_ns);
    EXPECT_EQ(done.size(), p == 2 ? 1u : 0u) << "packet " << p;
    for (Scan& scan : done) sweeps.push_back(std::move(scan));
  }
  ASSERT_EQ(sweeps.size(), 1u);
  EXPECT_EQ(sweeps[0].Size(), 12u + 12u + 2u);  // blocks at 358.80 and 359.00 of the third packet
  EXPECT_EQ(sweeps[0].start_stamp_ns, 5'000'000'000);
  const std::optional<Scan> next = decoder.Finish();
  ASSERT_TRUE(next);
  EXPECT_EQ(next->Size(), 6u + 12u);
  EXPECT_EQ(next->start_stamp_ns, 5'000'000'000 + 2 * packet_period_ns);
  const std::vector<NebulaPointFields> fields = decoder.TakeNebulaFields();
  ASSERT_EQ(fields.size(), 2u);
  EXPECT_FLOAT_EQ(fields[1].azimuth_rad[0], 0.0f);
  EXPECT_EQ(fields[1].time_stamp_ns[0], 6u * 110592u);  // block 6 of the packet the cloud is stamped with
}

}  // namespace
}  // namespace pgff::loaders

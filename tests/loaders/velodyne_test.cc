// The Velodyne readers on VeloView's test recordings (../shared/data/pcap/velodyne, golden values in
// vlp-16.test and monterey.test), the calibration files, and the HDL-32E IMU stream.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "packets/pcap_reader.h"
#include "packets/velodyne_calibration.h"
#include "packets/velodyne_pcap_source.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

using ::testing::HasSubstr;

constexpr const char* kVlp16Pcap = "pcap/velodyne/vlp-16-test-90deg-1-50-frames.pcap";
constexpr const char* kVlp16Xml = "pcap/velodyne/VLP-16.xml";
constexpr const char* kMontereyPcap = "pcap/velodyne/monterey-first-100-packets.pcap";
constexpr const char* kHdl32Xml = "pcap/velodyne/HDL-32.xml";
constexpr double kPrintedPrecision = 6e-6;  // the .test files print 6 significant digits
constexpr double kStandardGravity = 9.81;

std::vector<Frame> ReadAll(SequenceSource& source) {
  std::vector<Frame> frames;
  while (std::optional<Frame> frame = source.Next()) frames.push_back(std::move(*frame));
  return frames;
}

std::vector<Frame> ReadAll(const std::filesystem::path& pcap, const std::filesystem::path& calibration,
                           VelodyneModel model = VelodyneModel::kUnknown) {
  VelodynePcapOptions options;
  options.calibration_path = calibration;
  options.model = model;
  return ReadAll(*OpenVelodynePcap(pcap, options));
}

void ExpectPoint(const Scan& scan, std::size_t index, Eigen::Vector3d expected, float intensity) {
  ASSERT_LT(index, scan.Size());
  const Eigen::Vector3d point = scan.points_lidar[index].cast<double>();
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_NEAR(point[axis], expected[axis], kPrintedPrecision * std::max(1.0, std::abs(expected[axis])))
        << "point " << index << " axis " << axis;
  EXPECT_EQ(scan.intensity[index], intensity) << "point " << index;
}

// Per-point times inside the sweep, and increasing along each laser's points (its firing order).
void ExpectPointTimesInsideSweep(const Scan& scan) {
  ASSERT_TRUE(scan.HasTime());
  std::map<std::uint16_t, float> last_time_of_ring;
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    ASSERT_GE(scan.time_offset_s[i], 0.0f) << i;
    ASSERT_LE(scan.time_offset_s[i], static_cast<float>(scan.duration_s) + 1e-7f) << i;
    const auto [it, first] = last_time_of_ring.try_emplace(scan.ring[i], scan.time_offset_s[i]);
    if (!first) {
      ASSERT_GT(scan.time_offset_s[i], it->second) << "point " << i << " ring " << scan.ring[i];
      it->second = scan.time_offset_s[i];
    }
  }
}

TEST(VelodynePcapTest, Vlp16MatchesVeloViewFramesAndPoints) {
  PGFF_REQUIRE_SHARED_DATA(pcap, kVlp16Pcap);
  PGFF_REQUIRE_SHARED_DATA(xml, kVlp16Xml);
  const std::vector<Frame> frames = ReadAll(pcap, xml);
  ASSERT_EQ(frames.size(), 52u);
  EXPECT_EQ(frames[0].scan.Size(), 5736u);
  EXPECT_EQ(frames[2].scan.Size(), 13898u);
  EXPECT_EQ(frames[16].scan.Size(), 13860u);
  EXPECT_EQ(frames[51].scan.Size(), 274u);
  ExpectPoint(frames[16].scan, 0, {0.0801272, 6.04037, -1.61865}, 4);
  ExpectPoint(frames[16].scan, 13859, {-0.0308793, 4.91453, 1.31687}, 29);
  EXPECT_EQ(frames[16].scan.ring[0], 0);
  for (const Frame& frame : frames) EXPECT_TRUE(frame.imu.empty());
}

TEST(VelodynePcapTest, Hdl32eMatchesVeloViewFramesAndPoints) {
  PGFF_REQUIRE_SHARED_DATA(pcap, kMontereyPcap);
  PGFF_REQUIRE_SHARED_DATA(xml, kHdl32Xml);
  const std::vector<Frame> frames = ReadAll(pcap, xml);
  ASSERT_EQ(frames.size(), 19u);
  const std::map<std::size_t, std::size_t> counts = {{0, 27649}, {2, 49485}, {8, 49737}, {11, 49778}, {18, 396}};
  for (const auto& [frame, count] : counts) EXPECT_EQ(frames[frame].scan.Size(), count) << "frame " << frame;
  const Scan& scan = frames[8].scan;
  ExpectPoint(scan, 1, {0.0218793, 7.83493, -1.28724}, 1);
  ExpectPoint(scan, 4000, {4.34127, 8.20269, -1.97267}, 28);
  ExpectPoint(scan, 16000, {77.6108, -26.7235, 3.82785}, 63);
  ExpectPoint(scan, 49733, {-0.0050133, 5.74481, -1.79261}, 1);
}

TEST(VelodynePcapTest, BuiltInTablesDecodeLikeTheCalibrationFiles) {
  PGFF_REQUIRE_SHARED_DATA(pcap, kMontereyPcap);
  PGFF_REQUIRE_SHARED_DATA(xml, kHdl32Xml);
  const std::vector<Frame> with_file = ReadAll(pcap, xml);
  const std::vector<Frame> built_in = ReadAll(pcap, "");
  ASSERT_EQ(built_in.size(), with_file.size());
  const Scan &a = with_file[8].scan, &b = built_in[8].scan;
  ASSERT_EQ(a.Size(), b.Size());
  // The file's angles are the manual's to 1e-7 deg (float text): the same points to 0.1 mm at 80 m.
  for (std::size_t i = 0; i < a.Size(); i += 997) EXPECT_LT((a.points_lidar[i] - b.points_lidar[i]).norm(), 1e-4f) << i;
}

// The early VLP-16 firmware of this recording reports the HDL-32E product id: the model is forced.
TEST(VelodynePcapTest, ForcedVlp16ModelWithTheBuiltInTableMatchesVeloView) {
  PGFF_REQUIRE_SHARED_DATA(pcap, kVlp16Pcap);
  const std::vector<Frame> frames = ReadAll(pcap, "", VelodyneModel::kVlp16);
  ASSERT_EQ(frames.size(), 52u);
  ExpectPoint(frames[16].scan, 0, {0.0801272, 6.04037, -1.61865}, 4);
  ExpectPoint(frames[16].scan, 13859, {-0.0308793, 4.91453, 1.31687}, 29);
}

TEST(VelodynePcapTest, PointTimesLieInsideTheSweepAndFollowTheFiringOrder) {
  PGFF_REQUIRE_SHARED_DATA(vlp16, kVlp16Pcap);
  PGFF_REQUIRE_SHARED_DATA(monterey, kMontereyPcap);
  const std::vector<Frame> vlp = ReadAll(vlp16, "", VelodyneModel::kVlp16);
  const std::vector<Frame> hdl = ReadAll(monterey, "");
  // 20 Hz VLP-16 and ~11.8 Hz HDL-32E full sweeps (frame durations of the recordings).
  EXPECT_NEAR(vlp[16].scan.duration_s, 0.050, 0.001);
  EXPECT_NEAR(hdl[8].scan.duration_s, 0.0849, 0.001);
  for (const Frame* frame : {&vlp[0], &vlp[16], &vlp[51], &hdl[0], &hdl[8]}) ExpectPointTimesInsideSweep(frame->scan);
  for (std::size_t i = 1; i < vlp.size(); ++i)
    EXPECT_GE(vlp[i].scan.start_stamp_ns, vlp[i - 1].scan.EndStampNs()) << "frame " << i;
}

TEST(VelodynePcapTest, InfoNamesTheModelAndCountsIgnoredPositionPackets) {
  PGFF_REQUIRE_SHARED_DATA(pcap, kVlp16Pcap);
  PGFF_REQUIRE_SHARED_DATA(xml, kVlp16Xml);
  VelodynePcapOptions options;
  options.calibration_path = xml;
  std::unique_ptr<SequenceSource> source = OpenVelodynePcap(pcap, options);
  EXPECT_EQ(source->Info().format, "velodyne-pcap");
  EXPECT_EQ(source->Info().lidar_model, "VLP-16");
  EXPECT_FALSE(source->Info().has_imu);
  EXPECT_TRUE(source->Info().has_point_time);
  EXPECT_THAT(source->Info().point_time_note, HasSubstr("firing timing table, VLP-16"));
  ReadAll(*source);
  EXPECT_THAT(source->Info().warnings, ::testing::Contains(HasSubstr("367 position packets ignored")));
}

// The monterey recording is nearly static: the HDL-32E's accelerometers see gravity, its gyros only
// their bias and noise.
TEST(VelodynePcapTest, Hdl32eImuIsTheRecordedRateAndSeesGravity) {
  PGFF_REQUIRE_SHARED_DATA(pcap, kMontereyPcap);
  std::unique_ptr<SequenceSource> source = OpenVelodynePcap(pcap);
  EXPECT_EQ(source->Info().lidar_model, "HDL-32E");
  EXPECT_TRUE(source->Info().has_imu);
  const std::vector<Frame> frames = ReadAll(*source);
  ImuSamples imu;
  for (const Frame& frame : frames) {
    for (const ImuSample& sample : frame.imu) {
      EXPECT_GT(sample.stamp_ns, frame.scan.EndStampNs() - SecondsToNs(0.2));
      EXPECT_LE(sample.stamp_ns, frame.scan.EndStampNs());
      imu.push_back(sample);
    }
  }
  ASSERT_GE(imu.size(), 290u);  // 299 position packets; those after the last sweep's end are not in a frame
  const double rate_hz = (imu.size() - 1) / NsToSeconds(imu.back().stamp_ns - imu.front().stamp_ns);
  EXPECT_NEAR(rate_hz, 200.0, 5.0);
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero(), gyro_mean = Eigen::Vector3d::Zero();
  for (const ImuSample& s : imu) accel_mean += s.accel_mps2 / imu.size(), gyro_mean += s.gyro_rad_s / imu.size();
  // Measured 9.47 m/s^2: the uncalibrated ADIS accelerometers read 3.5 % low at the manual's scale.
  EXPECT_NEAR(accel_mean.norm(), kStandardGravity, 0.04 * kStandardGravity);
  EXPECT_GT(accel_mean.z(), 0.98 * accel_mean.norm());  // specific force up: z is up
  Eigen::Vector3d gyro_variance = Eigen::Vector3d::Zero();
  for (const ImuSample& s : imu) gyro_variance += (s.gyro_rad_s - gyro_mean).cwiseAbs2() / imu.size();
  // Static: the gyros vary by their noise only (measured ~0.017 rad/s); their bias is large (gyro 3
  // -0.51 rad/s), so |w| itself is not near 0.
  EXPECT_LT(gyro_variance.cwiseSqrt().maxCoeff(), 0.05);
}

TEST(VelodynePcapTest, VelodyneScanMessagesDecodeLikeThePcap) {
  PGFF_REQUIRE_SHARED_DATA(pcap, kVlp16Pcap);
  PcapReader reader(pcap);
  std::vector<msgs::VelodyneScan> messages(1);
  while (std::optional<UdpDatagram> datagram = reader.Next()) {
    if (datagram->dst_port != 2368) continue;
    msgs::VelodynePacket packet;
    packet.stamp_ns = datagram->stamp_ns;
    ASSERT_EQ(datagram->payload.size(), packet.data.size());
    std::copy(datagram->payload.begin(), datagram->payload.end(), packet.data.begin());
    if (messages.back().packets.size() == 76) messages.emplace_back();
    messages.back().packets.push_back(packet);
  }
  VelodyneDecoderOptions decoder_options;
  decoder_options.model = VelodyneModel::kVlp16;
  VelodyneDecoder decoder(std::nullopt, decoder_options);
  std::vector<Scan> sweeps;
  ImuSamples imu;
  for (std::size_t m = 0; m < messages.size(); ++m)
    DecodeVelodyneScan(messages[m], decoder, fmt::format("bag: message {}", m), sweeps, imu);
  if (std::optional<Scan> last = decoder.Finish()) sweeps.push_back(std::move(*last));
  const std::vector<Frame> frames = ReadAll(pcap, "", VelodyneModel::kVlp16);
  ASSERT_EQ(sweeps.size(), frames.size());
  EXPECT_EQ(sweeps[16].Size(), 13860u);
  EXPECT_EQ(sweeps[16].start_stamp_ns, frames[16].scan.start_stamp_ns);
  EXPECT_EQ(sweeps[16].points_lidar[5], frames[16].scan.points_lidar[5]);
}

}  // namespace
}  // namespace pgff::loaders

// The Velodyne decoder with nebula rules against the clouds tier4/nebula decoded from its own test bags
// (../shared/data/bags/ros2_velodyne: nebula_tests/data/velodyne vlp16 and vlp32), field by field. The
// bags are read with the log readers and the VelodyneScan decoder, as `pgff run <bag>` reads them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "bag/log_reader.h"
#include "msgs/decode.h"
#include "packets/velodyne_calibration.h"
#include "packets/velodyne_decoder.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;

constexpr const char* kVlp16Bag = "bags/ros2_velodyne/nebula_velodyne_vlp16/1673400471837873222";
constexpr const char* kVlp16Pcd = "bags/ros2_velodyne/nebula_velodyne_vlp16/1673400472138016708.pcd";
constexpr const char* kVlp32Bag = "bags/ros2_velodyne/nebula_velodyne_vlp32/1713492677464078412";
constexpr const char* kVlp32Pcd = "bags/ros2_velodyne/nebula_velodyne_vlp32/1713492677464078412.pcd";
constexpr const char* kCalibrationDir = "bags/ros2_velodyne/calibration";
constexpr TimeNs kVlp16PcdMessageNs = 1673400472138016708;  // the PCD is named by the bag message's log stamp
constexpr TimeNs kVlp32PcdMessageNs = 1713492677464078412;

// A binary PCD (v0.7, COUNT 1 per field) as one column of doubles per field.
struct PcdCloud {
  std::size_t points = 0;
  std::map<std::string, std::vector<double>> fields;
};

double ReadValue(const char* bytes, char type, int size) {
  if (type == 'F' && size == 4) {
    float v;
    std::memcpy(&v, bytes, 4);
    return v;
  }
  if (type == 'U' && size == 1) return static_cast<std::uint8_t>(bytes[0]);
  if (type == 'U' && size == 2) {
    std::uint16_t v;
    std::memcpy(&v, bytes, 2);
    return v;
  }
  if (type == 'U' && size == 4) {
    std::uint32_t v;
    std::memcpy(&v, bytes, 4);
    return v;
  }
  ADD_FAILURE() << "PCD field type " << type << size << " not handled";
  return 0.0;
}

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

PcdCloud ReadBinaryPcd(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::map<std::string, std::vector<std::string>> header;
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> words = Words(line);
    if (words.empty() || words[0][0] == '#') continue;
    header[words[0]] = std::vector<std::string>(words.begin() + 1, words.end());
    if (words[0] == "DATA") break;
  }
  EXPECT_EQ(header["DATA"], std::vector<std::string>{"binary"}) << path;
  const std::vector<std::string>& names = header["FIELDS"];
  PcdCloud cloud;
  cloud.points = std::stoul(header["POINTS"].at(0));
  int stride = 0;
  for (const std::string& size : header["SIZE"]) stride += std::stoi(size);
  std::vector<char> data(cloud.points * stride);
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  EXPECT_EQ(static_cast<std::size_t>(in.gcount()), data.size()) << path;
  for (std::size_t i = 0, offset = 0; i < names.size(); ++i) {
    const int size = std::stoi(header["SIZE"][i]);
    std::vector<double>& column = cloud.fields[names[i]];
    for (std::size_t p = 0; p < cloud.points; ++p)
      column.push_back(ReadValue(&data[p * stride + offset], header["TYPE"][i][0], size));
    offset += size;
  }
  return cloud;
}

struct DecodedSweep {
  TimeNs message_log_stamp_ns = 0;  ///< the log stamp of the message whose packets completed it
  Scan scan;
  NebulaPointFields fields;
};

// Every sweep the bag decodes to with `options`. With `whole_second_stamps` each packet is stamped with
// its whole seconds only, as nebula's test fed its decoder (ParseCloudPacket(pkt.data, pkt.stamp.sec)).
std::vector<DecodedSweep> DecodeBag(const fs::path& bag, const VelodyneCalibration& calibration,
                                    const VelodyneDecoderOptions& options, bool whole_second_stamps) {
  std::unique_ptr<LogReader> reader = OpenLogReader(bag);
  VelodyneDecoder decoder(calibration, options);
  std::vector<DecodedSweep> decoded;
  ImuSamples imu;
  while (std::optional<LogMessage> message = reader->Next()) {
    const LogTopic& topic = reader->Topics().at(message->topic);
    if (msgs::KindOfType(topic.type) != msgs::MessageKind::kVelodyneScan) continue;
    const std::string what = fmt::format("{}: message {}", bag.string(), message->index);
    msgs::VelodyneScan scan =
        msgs::DecodeVelodyneScan(topic, ByteSpan(message->data.data(), message->data.size()), what);
    if (whole_second_stamps)
      for (msgs::VelodynePacket& packet : scan.packets) packet.stamp_ns -= packet.stamp_ns % 1'000'000'000;
    std::vector<Scan> sweeps;
    DecodeVelodyneScan(scan, decoder, what, sweeps, imu);
    std::vector<NebulaPointFields> fields = decoder.TakeNebulaFields();
    EXPECT_EQ(fields.size(), sweeps.size());
    for (std::size_t i = 0; i < sweeps.size() && i < fields.size(); ++i)
      decoded.push_back({message->log_stamp_ns, std::move(sweeps[i]), std::move(fields[i])});
  }
  return decoded;
}

const DecodedSweep* SweepOfMessage(const std::vector<DecodedSweep>& sweeps, TimeNs log_stamp_ns) {
  for (const DecodedSweep& sweep : sweeps)
    if (sweep.message_log_stamp_ns == log_stamp_ns) return &sweep;
  return nullptr;
}

// The largest |ours - nebula's| of one field over the cloud.
template <typename Ours>
double MaxDifference(const std::vector<Ours>& ours, const std::vector<double>& expected) {
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(ours.size(), expected.size()); ++i)
    worst = std::max(worst, std::abs(static_cast<double>(ours[i]) - expected[i]));
  return worst;
}

double MaxXyzDifference(const Scan& scan, const PcdCloud& pcd) {
  double worst = 0.0;
  const char* axes[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<double>& expected = pcd.fields.at(axes[axis]);
    for (std::size_t i = 0; i < std::min(scan.Size(), expected.size()); ++i)
      worst = std::max(worst, std::abs(static_cast<double>(scan.points_lidar[i][axis]) - expected[i]));
  }
  return worst;
}

VelodyneDecoderOptions NebulaVlp16Options() {
  // nebula_tests/velodyne/velodyne_ros_decoder_test_vlp16.cpp parameters.
  VelodyneDecoderOptions options;
  options.rules = VelodyneRules::kNebula;
  options.nebula.scan_phase_deg = 0.0;
  options.nebula.cloud_min_angle_deg = 0;
  options.nebula.cloud_max_angle_deg = 359;
  options.min_range_m = 0.3;
  options.max_range_m = 300.0;
  return options;
}

VelodyneDecoderOptions NebulaVlp32Options() {
  // nebula_tests/velodyne/velodyne_ros_decoder_test_vlp32.cpp parameters; the expected cloud predates
  // the scan-phase cut (one cloud per VelodyneScan message, ConvertScanToPointcloud).
  VelodyneDecoderOptions options;
  options.rules = VelodyneRules::kNebula;
  options.nebula.cut = NebulaSweepCut::kPerMessage;
  options.nebula.scan_phase_deg = 180.0;
  options.nebula.cloud_min_angle_deg = 270;
  options.nebula.cloud_max_angle_deg = 90;
  options.min_range_m = 0.4;
  options.max_range_m = 50.0;
  return options;
}

void Report(const std::string& name, double value) {
  testing::Test::RecordProperty(name, fmt::format("{:.9g}", value));
  std::printf("%s = %.9g\n", name.c_str(), value);
}

// We evaluate nebula's float expressions in its operand order with the same float sin / cos tables, so
// the points come out bit-identical (measured: 0). The bound leaves room for another libm's sinf / cosf
// (1 ulp: 6e-8 relative, 3 um at the VLP-32's 50 m range), far below the 2 mm distance resolution.
constexpr double kXyzToleranceM = 1e-5;
constexpr double kAngleToleranceRad = 1e-6;   // float azimuth table entries and float sines (measured: 0)
constexpr double kDistanceToleranceM = 1e-6;  // float raw * resolution (measured: 0)
// nebula truncates (packet time - scan time + offset) * 1e9 to uint32 ns: 1 ns below our rounded offset.
constexpr double kTimeTruncationNs = 1.0;
// nebula re-bases the points carried into the next cloud as scan_timestamp + 1e-9 t - last_packet in
// double seconds since the epoch, where an ulp is 2^-23 s = 238 ns: rounding to it moves them by up to
// half of that (measured: 119 ns).
constexpr double kCarriedTimeToleranceNs = 120.0;

std::size_t CountDifferent(const std::vector<std::uint16_t>& ours, const std::vector<double>& expected) {
  std::size_t different = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) different += ours[i] != expected.at(i);
  return different;
}

template <typename Ours>
std::size_t CountDifferent(const std::vector<Ours>& ours, const std::vector<double>& expected) {
  std::size_t different = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) different += static_cast<double>(ours[i]) != expected.at(i);
  return different;
}

TEST(NebulaPcdTest, Vlp16CloudMatchesNebulaFieldByField) {
  PGFF_REQUIRE_SHARED_DATA(bag, kVlp16Bag);
  PGFF_REQUIRE_SHARED_DATA(pcd_path, kVlp16Pcd);
  PGFF_REQUIRE_SHARED_DATA(calibration_dir, kCalibrationDir);
  const PcdCloud pcd = ReadBinaryPcd(pcd_path);
  const std::vector<DecodedSweep> sweeps =
      DecodeBag(bag, ReadVelodyneCalibration(calibration_dir / "VLP16.yaml"), NebulaVlp16Options(), true);
  // Each message ends with the packet that passes azimuth 0, so each completes one cloud.
  ASSERT_EQ(sweeps.size(), 4u);
  const DecodedSweep* sweep = SweepOfMessage(sweeps, kVlp16PcdMessageNs);
  ASSERT_NE(sweep, nullptr) << "no sweep completed in the PCD's message";
  ASSERT_EQ(pcd.points, 14831u);
  ASSERT_EQ(sweep->scan.Size(), pcd.points);
  const Scan& scan = sweep->scan;
  const NebulaPointFields& fields = sweep->fields;
  const double xyz = MaxXyzDifference(scan, pcd);
  Report("vlp16_max_xyz_diff_m", xyz);
  EXPECT_LE(xyz, kXyzToleranceM);
  EXPECT_EQ(CountDifferent(scan.intensity, pcd.fields.at("intensity")), 0u);
  EXPECT_EQ(CountDifferent(scan.ring, pcd.fields.at("channel")), 0u);
  EXPECT_EQ(CountDifferent(fields.return_type, pcd.fields.at("return_type")), 0u);
  const double azimuth = MaxDifference(fields.azimuth_rad, pcd.fields.at("azimuth"));
  const double elevation = MaxDifference(fields.elevation, pcd.fields.at("elevation"));
  const double distance = MaxDifference(fields.distance_m, pcd.fields.at("distance"));
  Report("vlp16_max_azimuth_diff_rad", azimuth);
  Report("vlp16_max_elevation_diff", elevation);
  Report("vlp16_max_distance_diff_m", distance);
  EXPECT_LE(azimuth, kAngleToleranceRad);
  EXPECT_LE(elevation, kAngleToleranceRad);
  EXPECT_LE(distance, kDistanceToleranceM);
  // The cloud opens with the 95 returns of the previous message's last packet (0.30..2.28 degrees,
  // past the phase: carried over), then this message's packets from 2.69 degrees.
  constexpr std::size_t kCarried = 95;
  EXPECT_NEAR(fields.azimuth_rad[kCarried - 1], 2.28 * M_PI / 180.0, 1e-6);
  EXPECT_NEAR(fields.azimuth_rad[kCarried], 2.69 * M_PI / 180.0, 1e-6);
  const std::vector<double>& time_stamp = pcd.fields.at("time_stamp");
  const std::vector<std::uint32_t> ours(fields.time_stamp_ns.begin(), fields.time_stamp_ns.end());
  const double carried =
      MaxDifference(std::vector<std::uint32_t>(ours.begin(), ours.begin() + kCarried),
                    std::vector<double>(time_stamp.begin(), time_stamp.begin() + kCarried));
  const double rest = MaxDifference(std::vector<std::uint32_t>(ours.begin() + kCarried, ours.end()),
                                    std::vector<double>(time_stamp.begin() + kCarried, time_stamp.end()));
  Report("vlp16_max_time_stamp_diff_carried_ns", carried);
  Report("vlp16_max_time_stamp_diff_ns", rest);
  EXPECT_LE(carried, kCarriedTimeToleranceNs);
  EXPECT_LE(rest, kTimeTruncationNs);
  // The test bag stamps every packet of this message with second 1673400472: the cloud's stamp is it.
  EXPECT_EQ(scan.start_stamp_ns, 1673400472'000000000);
}

TEST(NebulaPcdTest, Vlp32CloudMatchesNebulaPointByPoint) {
  PGFF_REQUIRE_SHARED_DATA(bag, kVlp32Bag);
  PGFF_REQUIRE_SHARED_DATA(pcd_path, kVlp32Pcd);
  PGFF_REQUIRE_SHARED_DATA(calibration_dir, kCalibrationDir);
  const PcdCloud pcd = ReadBinaryPcd(pcd_path);
  const std::vector<DecodedSweep> sweeps =
      DecodeBag(bag, ReadVelodyneCalibration(calibration_dir / "VLP32.yaml"), NebulaVlp32Options(), false);
  ASSERT_EQ(sweeps.size(), 5u);  // one per message
  const DecodedSweep* sweep = SweepOfMessage(sweeps, kVlp32PcdMessageNs);
  ASSERT_NE(sweep, nullptr) << "no sweep completed in the PCD's message";
  // All returns in (0.4, 50) m of the message's blocks at azimuth >= 270 or <= 90 degrees.
  ASSERT_EQ(pcd.points, 26216u);
  ASSERT_EQ(sweep->scan.Size(), pcd.points);
  const double xyz = MaxXyzDifference(sweep->scan, pcd);
  Report("vlp32_max_xyz_diff_m", xyz);
  EXPECT_LE(xyz, kXyzToleranceM);
  // Strongest-return packets: nebula ReturnType::STRONGEST on every point.
  EXPECT_EQ(std::count(sweep->fields.return_type.begin(), sweep->fields.return_type.end(), 3), 26216);
  // The message's first packet stamp, 1713492677.327771785, is the cloud's.
  EXPECT_EQ(sweep->scan.start_stamp_ns, 1713492677'327771785);
}

// With the packets' own stamps (nebula's driver; its test passed whole seconds only) the geometry is the
// same and the times are the packets' spacing: the cloud starts at the stamp of the packet its carried
// points came from, the previous message's last one, and spans about one turn.
TEST(NebulaPcdTest, Vlp16WithPacketStampsKeepsTheGeometryAndTimesTheTurn) {
  PGFF_REQUIRE_SHARED_DATA(bag, kVlp16Bag);
  PGFF_REQUIRE_SHARED_DATA(pcd_path, kVlp16Pcd);
  PGFF_REQUIRE_SHARED_DATA(calibration_dir, kCalibrationDir);
  const PcdCloud pcd = ReadBinaryPcd(pcd_path);
  const std::vector<DecodedSweep> sweeps =
      DecodeBag(bag, ReadVelodyneCalibration(calibration_dir / "VLP16.yaml"), NebulaVlp16Options(), false);
  const DecodedSweep* sweep = SweepOfMessage(sweeps, kVlp16PcdMessageNs);
  ASSERT_NE(sweep, nullptr);
  ASSERT_EQ(sweep->scan.Size(), pcd.points);
  EXPECT_LE(MaxXyzDifference(sweep->scan, pcd), kXyzToleranceM);
  EXPECT_EQ(sweep->scan.start_stamp_ns, 1673400472'037683248);
  // The latest return: the last-but-one packet (stamp 1673400472.136553525; the last packet's blocks lie
  // past the 359 degree cloud limit but its first), block 10, second firing, laser 15, at nebula's
  // single-return table time (2 x 10 + 1) 55.296 + 15 x 2.304 us.
  EXPECT_NEAR(sweep->scan.duration_s, 0.136553525 - 0.037683248 + 21 * 55.296e-6 + 15 * 2.304e-6, 1e-6);
  // Carried points keep their own packet's time: the first is the firing time of laser 1 (dsr 1).
  EXPECT_EQ(sweep->fields.time_stamp_ns[0], 2304u);
}

}  // namespace
}  // namespace pgff::loaders

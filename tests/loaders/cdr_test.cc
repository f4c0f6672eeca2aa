// CDR (XCDR1) encoders and decoders: round trips, a big-endian buffer built by hand, truncated and
// corrupt buffers.
#include "msgs/cdr.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>

#include "msgs/cdr_stream.h"
#include "pgff/common/error.h"

namespace pgff::loaders::msgs {
namespace {

using ::testing::HasSubstr;

std::string InputErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no InputError)";
}

PointCloud2 MakeCloud() {
  PointCloud2 cloud;
  cloud.header.stamp_ns = 1'713'492'677'464'078'412;
  cloud.header.frame_id = "lidar";  // 6 bytes with the NUL: what follows needs padding
  cloud.height = 1;
  cloud.width = 3;
  cloud.fields = {
      {"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"intensity", 12, 7, 1}, {"ring", 16, 4, 1}};
  cloud.point_step = 18;
  cloud.row_step = 54;
  cloud.data.resize(54);
  for (std::size_t i = 0; i < cloud.data.size(); ++i) cloud.data[i] = static_cast<std::uint8_t>(i * 13 + 1);
  cloud.is_dense = true;
  return cloud;
}

TEST(CdrTest, PointCloud2RoundTripKeepsEveryField) {
  const PointCloud2 cloud = MakeCloud();
  const std::vector<std::uint8_t> bytes = cdr::Encode(cloud);
  EXPECT_EQ(bytes[1], 0x01);  // little-endian encapsulation
  const PointCloud2 decoded = cdr::DecodePointCloud2(bytes, "cloud");
  EXPECT_EQ(decoded.header.stamp_ns, cloud.header.stamp_ns);
  EXPECT_EQ(decoded.header.frame_id, "lidar");
  EXPECT_EQ(decoded.height, 1u);
  EXPECT_EQ(decoded.width, 3u);
  ASSERT_EQ(decoded.fields.size(), 5u);
  EXPECT_EQ(decoded.fields[3].name, "intensity");
  EXPECT_EQ(decoded.fields[3].offset, 12u);
  EXPECT_EQ(decoded.fields[4].datatype, 4);
  EXPECT_EQ(decoded.fields[4].count, 1u);
  EXPECT_FALSE(decoded.is_bigendian);
  EXPECT_EQ(decoded.point_step, 18u);
  EXPECT_EQ(decoded.row_step, 54u);
  EXPECT_EQ(decoded.data, cloud.data);
  EXPECT_TRUE(decoded.is_dense);
}

TEST(CdrTest, ImuRoundTripKeepsValuesAndCovariances) {
  Imu imu;
  imu.header.stamp_ns = 42'000'000'123;
  imu.header.frame_id = "imu_link";
  imu.orientation = Eigen::Quaterniond(0.5, -0.5, 0.5, 0.5);
  imu.angular_velocity = {0.01, -0.02, 0.3};
  imu.linear_acceleration = {0.1, 0.2, 9.81};
  for (int i = 0; i < 9; ++i) {
    imu.orientation_covariance[i] = i * 0.1;
    imu.angular_velocity_covariance[i] = -i * 0.01;
    imu.linear_acceleration_covariance[i] = i * i * 1e-3;
  }
  const Imu decoded = cdr::DecodeImu(cdr::Encode(imu), "imu");
  EXPECT_EQ(decoded.header.stamp_ns, 42'000'000'123);
  EXPECT_EQ(decoded.header.frame_id, "imu_link");
  EXPECT_EQ(decoded.orientation.coeffs(), imu.orientation.coeffs());
  EXPECT_EQ(decoded.angular_velocity, imu.angular_velocity);
  EXPECT_EQ(decoded.linear_acceleration, imu.linear_acceleration);
  EXPECT_EQ(decoded.orientation_covariance, imu.orientation_covariance);
  EXPECT_EQ(decoded.angular_velocity_covariance, imu.angular_velocity_covariance);
  EXPECT_EQ(decoded.linear_acceleration_covariance, imu.linear_acceleration_covariance);
}

TEST(CdrTest, PoseStampedRoundTripKeepsThePose) {
  StampedPose pose;
  pose.header.stamp_ns = -1'500'000'000;  // before the epoch: sec -2, nanosec 500000000
  pose.header.frame_id = "map";
  pose.pose =
      Eigen::Translation3d(1.0, -2.0, 3.5) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const StampedPose decoded = cdr::DecodePoseStamped(cdr::EncodePoseStamped(pose), "pose");
  EXPECT_EQ(decoded.header.stamp_ns, -1'500'000'000);
  EXPECT_EQ(decoded.header.frame_id, "map");
  EXPECT_TRUE(decoded.pose.isApprox(pose.pose, 1e-12));
}

// Big-endian bytes of a value.
template <typename T>
void PutBigEndian(std::vector<std::uint8_t>& out, T value) {
  const auto bits = std::bit_cast<std::array<std::uint8_t, sizeof(T)>>(value);
  out.insert(out.end(), bits.rbegin(), bits.rend());
}

TEST(CdrTest, BigEndianPoseStampedBuiltByHandDecodes) {
  std::vector<std::uint8_t> bytes = {0x00, 0x00, 0x00, 0x00};  // CDR_BE
  PutBigEndian<std::int32_t>(bytes, 17);
  PutBigEndian<std::uint32_t>(bytes, 250'000'000);
  PutBigEndian<std::uint32_t>(bytes, 5);
  for (const char c : std::string("base")) bytes.push_back(static_cast<std::uint8_t>(c));
  bytes.push_back(0);
  bytes.insert(bytes.end(), 7, 0);  // body offset 17 -> 24: doubles align to 8 after the header
  for (const double value : {1.25, -4.0, 100.5}) PutBigEndian(bytes, value);
  for (const double value : {0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)})
    PutBigEndian(bytes, value);  // 90 deg about z

  const StampedPose pose = cdr::DecodePoseStamped(bytes, "big-endian pose");
  EXPECT_EQ(pose.header.stamp_ns, 17'250'000'000);
  EXPECT_EQ(pose.header.frame_id, "base");
  EXPECT_EQ(pose.pose.translation(), Eigen::Vector3d(1.25, -4.0, 100.5));
  EXPECT_TRUE((pose.pose.rotation() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(CdrTest, TruncatedImuNamesTheFieldItStopsIn) {
  Imu imu;
  std::vector<std::uint8_t> bytes = cdr::Encode(imu);
  bytes.resize(bytes.size() - 12);
  const std::string error = InputErrorOf([&] { cdr::DecodeImu(bytes, "imu message 3"); });
  EXPECT_THAT(error, HasSubstr("imu message 3"));
  EXPECT_THAT(error, HasSubstr("linear_acceleration_covariance"));
}

TEST(CdrTest, SequenceCountBeyondTheBytesLeftThrowsBeforeAllocating) {
  cdr::CdrWriter writer;
  writer.WriteTime(0);
  writer.WriteString("velodyne");
  writer.Write<std::uint32_t>(0xFFFFFFFFu);  // packets
  const std::string error = InputErrorOf([&] { cdr::DecodeVelodyneScan(writer.Finish(), "scan"); });
  EXPECT_THAT(error, HasSubstr("packets holds 4294967295 elements"));
}

TEST(CdrTest, Xcdr2EncapsulationIsRejected) {
  const std::vector<std::uint8_t> bytes = {0x00, 0x07, 0x00, 0x00, 1, 0, 0, 0, 0};
  EXPECT_THAT(InputErrorOf([&] { cdr::DecodeString(bytes, "s"); }), HasSubstr("not plain CDR"));
}

void WriteTransform(cdr::CdrWriter& out, TimeNs stamp_ns, const std::string& parent, const std::string& child,
                    double x) {
  out.WriteTime(stamp_ns);
  out.WriteString(parent);
  out.WriteString(child);
  for (const double value : {x, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0}) out.Write(value);
}

TEST(CdrTest, TfMessageDecodesEveryTransform) {
  cdr::CdrWriter writer;
  writer.WriteSequenceLength(2);
  WriteTransform(writer, 5, "odom", "base_link", 1.5);
  WriteTransform(writer, 6, "base_link", "velodyne", -0.25);
  const std::vector<StampedPose> poses = cdr::DecodeTfMessage(writer.Finish(), "tf");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].header.frame_id, "odom");
  EXPECT_EQ(poses[0].child_frame_id, "base_link");
  EXPECT_EQ(poses[1].header.stamp_ns, 6);
  EXPECT_EQ(poses[1].child_frame_id, "velodyne");
  EXPECT_DOUBLE_EQ(poses[1].pose.translation().x(), -0.25);
}

TEST(CdrTest, OdometryDecodesThePoseAndChildFrame) {
  cdr::CdrWriter writer;
  writer.WriteTime(7'000'000'001);
  writer.WriteString("odom");
  writer.WriteString("base_link");
  for (const double value : {3.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0}) writer.Write(value);
  for (int i = 0; i < 36; ++i) writer.Write(0.0);  // pose.covariance; the twist is not read
  const StampedPose odometry = cdr::DecodeOdometry(writer.Finish(), "odom");
  EXPECT_EQ(odometry.header.stamp_ns, 7'000'000'001);
  EXPECT_EQ(odometry.child_frame_id, "base_link");
  EXPECT_EQ(odometry.pose.translation(), Eigen::Vector3d(3.0, 2.0, 1.0));
}

TEST(CdrTest, ZeroQuaternionPoseIsAnInputError) {
  cdr::CdrWriter writer;
  writer.WriteTime(0);
  writer.WriteString("map");
  for (int i = 0; i < 7; ++i) writer.Write(0.0);
  EXPECT_THAT(InputErrorOf([&] { cdr::DecodePoseStamped(writer.Finish(), "pose"); }),
              HasSubstr("not a valid pose"));
}

TEST(CdrTest, DefinitionListsTheTypeAndItsDependencies) {
  const std::string text = cdr::Definition("sensor_msgs/msg/PointCloud2");
  EXPECT_EQ(text.rfind("std_msgs/Header header\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("uint8[] data\n"));
  EXPECT_THAT(text, HasSubstr("\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\n"));
  EXPECT_THAT(text, HasSubstr("\nMSG: sensor_msgs/PointField\n"));
  EXPECT_EQ(cdr::Definition("sensor_msgs/Imu"), cdr::Definition("sensor_msgs/msg/Imu"));
  EXPECT_THROW(cdr::Definition("std_msgs/msg/Bool"), InputError);
}

}  // namespace
}  // namespace pgff::loaders::msgs

// ROS 1 message serialization: encode -> decode round trips, the byte layout of a known message, and
// truncated or inflated buffers failing with the field's name before anything is allocated.
#include "msgs/ros1_serialization.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

namespace pgff::loaders::msgs::ros1 {
namespace {

using ::testing::HasSubstr;

PointCloud2 SampleCloud() {
  PointCloud2 cloud;
  cloud.header = {42, 1'700'000'000'123'456'789, "os_lidar"};
  cloud.height = 1;
  cloud.width = 3;
  cloud.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"t", 12, 6, 1}};
  cloud.point_step = 16;
  cloud.row_step = 48;
  cloud.data.resize(48);
  for (std::size_t i = 0; i < cloud.data.size(); ++i) cloud.data[i] = static_cast<std::uint8_t>(i * 5);
  cloud.is_dense = true;
  return cloud;
}

std::string DecodeError(ByteSpan bytes) {
  try {
    DecodeImu(bytes, "bag.bag: message 7");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Ros1SerializationTest, PointCloud2RoundTripKeepsEveryField) {
  const PointCloud2 cloud = SampleCloud();
  const auto bytes = Encode(cloud);
  // header 4+8+4+8, height/width 8, 4 fields of (4+1)+4+1+4, bool, steps 8, data 4+48, bool
  EXPECT_EQ(bytes.size(), 24u + 8 + 4 + 4 * 14 + 1 + 8 + 52 + 1);
  const PointCloud2 decoded = DecodePointCloud2(bytes, "test");
  EXPECT_EQ(decoded.header.seq, 42u);
  EXPECT_EQ(decoded.header.stamp_ns, cloud.header.stamp_ns);
  EXPECT_EQ(decoded.header.frame_id, "os_lidar");
  EXPECT_EQ(decoded.width, 3u);
  ASSERT_EQ(decoded.fields.size(), 4u);
  EXPECT_EQ(decoded.fields[3].name, "t");
  EXPECT_EQ(decoded.fields[3].offset, 12u);
  EXPECT_EQ(decoded.fields[3].datatype, 6);
  EXPECT_EQ(decoded.point_step, 16u);
  EXPECT_EQ(decoded.row_step, 48u);
  EXPECT_EQ(decoded.data, cloud.data);
  EXPECT_TRUE(decoded.is_dense);
  EXPECT_FALSE(decoded.is_bigendian);
}

TEST(Ros1SerializationTest, ImuRoundTripKeepsValuesAndTheRosFieldOrder) {
  Imu imu;
  imu.header = {3, 5'000'000'007, "imu"};
  imu.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  imu.angular_velocity = {0.1, -0.2, 0.3};
  imu.linear_acceleration = {0.0, 0.0, 9.81};
  imu.linear_acceleration_covariance[8] = 0.04;
  const auto bytes = Encode(imu);
  ASSERT_EQ(bytes.size(), 4u + 8 + 4 + 3 + (4 + 9 + 3 + 9 + 3 + 9) * 8);
  double first_quaternion_value;  // geometry_msgs/Quaternion is x, y, z, w
  std::memcpy(&first_quaternion_value, bytes.data() + 19, 8);
  EXPECT_EQ(first_quaternion_value, 0.5);
  std::uint32_t stamp_nsec;
  std::memcpy(&stamp_nsec, bytes.data() + 8, 4);
  EXPECT_EQ(stamp_nsec, 7u);
  const Imu decoded = DecodeImu(bytes, "test");
  EXPECT_EQ(decoded.header.stamp_ns, 5'000'000'007);
  EXPECT_EQ(decoded.orientation.coeffs(), imu.orientation.coeffs());
  EXPECT_EQ(decoded.angular_velocity, imu.angular_velocity);
  EXPECT_EQ(decoded.linear_acceleration, imu.linear_acceleration);
  EXPECT_EQ(decoded.linear_acceleration_covariance[8], 0.04);
}

TEST(Ros1SerializationTest, PoseStampedRoundTripKeepsThePose) {
  StampedPose pose;
  pose.header = {0, 12'000'000'000, "map"};
  pose.pose = Eigen::Translation3d(1.0, -2.0, 3.5) * Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 0.6, 0.8));
  const StampedPose decoded = DecodePoseStamped(EncodePoseStamped(pose), "test");
  EXPECT_EQ(decoded.header.frame_id, "map");
  EXPECT_EQ(decoded.header.stamp_ns, 12'000'000'000);
  EXPECT_TRUE(decoded.pose.translation().isApprox(Eigen::Vector3d(1.0, -2.0, 3.5), 1e-15));
  EXPECT_TRUE(decoded.pose.linear().isApprox(pose.pose.linear(), 1e-12));
}

TEST(Ros1SerializationTest, TruncatedImuNamesTheFieldItEndsIn) {
  const auto bytes = Encode(Imu{});
  EXPECT_THAT(DecodeError(ByteSpan(bytes).first(bytes.size() - 1)),
              HasSubstr("bag.bag: message 7: truncated at byte"));
  EXPECT_THAT(DecodeError(ByteSpan(bytes).first(bytes.size() - 1)),
              HasSubstr("linear_acceleration_covariance"));
  EXPECT_THAT(DecodeError(ByteSpan(bytes).first(10)), HasSubstr("header.stamp"));
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_THAT(DecodeError(longer), HasSubstr("1 bytes are left after the sensor_msgs/Imu message"));
}

TEST(Ros1SerializationTest, ArrayLengthBeyondTheBufferIsRejectedBeforeAllocating) {
  auto bytes = Encode(SampleCloud());
  const std::uint32_t huge = 0xFFFFFFF0;
  std::memcpy(bytes.data() + 32, &huge, 4);  // the fields count, after header (24) + height + width
  try {
    DecodePointCloud2(bytes, "test");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("fields has 4294967280 elements"));
  }
}

TEST(Ros1SerializationTest, TfMessageDecodesEachTransform) {
  // Two TransformStamped encoded by hand: header, child_frame_id, translation, rotation (x y z w).
  std::vector<std::uint8_t> bytes;
  const auto put = [&](const auto value) {
    const auto* raw = reinterpret_cast<const std::uint8_t*>(&value);
    bytes.insert(bytes.end(), raw, raw + sizeof value);
  };
  const auto put_string = [&](const std::string& text) {
    put(static_cast<std::uint32_t>(text.size()));
    bytes.insert(bytes.end(), text.begin(), text.end());
  };
  put(std::uint32_t{2});
  for (int i = 0; i < 2; ++i) {
    put(std::uint32_t{0});
    put(static_cast<std::uint32_t>(10 + i));
    put(std::uint32_t{0});
    put_string("odom");
    put_string(i == 0 ? "base_link" : "lidar");
    for (const double value : {1.0 * i, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0}) put(value);
  }
  const auto transforms = DecodeTfMessage(bytes, "test");
  ASSERT_EQ(transforms.size(), 2u);
  EXPECT_EQ(transforms[1].child_frame_id, "lidar");
  EXPECT_EQ(transforms[1].header.stamp_ns, 11'000'000'000);
  EXPECT_EQ(transforms[1].pose.translation(), Eigen::Vector3d(1.0, 2.0, 3.0));
}

TEST(Ros1SerializationTest, DefinitionsConcatenateDependenciesAsGendepsDoes) {
  const std::string separator = "\n" + std::string(80, '=') + "\n";
  const std::string cloud = Definition("sensor_msgs/PointCloud2");
  EXPECT_EQ(cloud.rfind("Header header\nuint32 height\n", 0), 0u);
  EXPECT_THAT(cloud, HasSubstr("bool is_dense\n" + separator + "MSG: std_msgs/Header\nuint32 seq\n"));
  EXPECT_THAT(cloud, HasSubstr(separator + "MSG: sensor_msgs/PointField\nuint8 INT8    = 1\n"));
  EXPECT_THAT(Definition("sensor_msgs/Imu"), HasSubstr("MSG: geometry_msgs/Vector3\n"));
  EXPECT_THAT(Definition("geometry_msgs/PoseStamped"), HasSubstr("MSG: geometry_msgs/Point\n"));
  EXPECT_EQ(Definition("std_msgs/Float64"), "");
  EXPECT_EQ(KnownMd5("sensor_msgs/PointCloud2"), "1158d486dd51d683ce2f1be655c3c181");
  EXPECT_EQ(KnownMd5("tf2_msgs/TFMessage"), "94810edda583a504dfda3829e70d7eec");
  EXPECT_EQ(KnownMd5("std_msgs/Float64"), "");
}

}  // namespace
}  // namespace pgff::loaders::msgs::ros1

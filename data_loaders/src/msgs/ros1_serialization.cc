// Decoders of ROS 1 serialized messages (http://wiki.ros.org/msg, "Serialization"): fields in definition
// order, little-endian, no padding; strings and variable arrays are a uint32 count then the elements.
#include "msgs/ros1_serialization.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bag/rosbag1_records.h"
#include "pgff/common/error.h"

namespace pgff::loaders::msgs::ros1 {
namespace {

constexpr std::size_t kHeaderMinBytes = 4 + 8 + 4;  // seq, stamp, frame_id length
constexpr std::size_t kPointFieldMinBytes = 4 + 4 + 1 + 4;
constexpr std::size_t kVelodynePacketBytes = 8 + 1206;
constexpr std::size_t kTransformStampedMinBytes = kHeaderMinBytes + 4 + 7 * 8;

class MessageReader {
 public:
  MessageReader(ByteSpan bytes, const std::string& what) : cursor_(bytes, what) {}

  template <typename T>
  T Get(std::string_view field) {
    return cursor_.Read<T>(field);
  }
  /// A variable array's length, checked against the bytes left (`min_element_bytes` each) before the
  /// caller allocates.
  std::uint32_t ArrayLength(std::string_view field, std::size_t min_element_bytes) {
    const auto count = cursor_.Read<std::uint32_t>(field);
    if (std::uint64_t{count} * min_element_bytes > cursor_.Remaining())
      throw InputError(fmt::format("{}: {} has {} elements, which need at least {} bytes; {} are left",
                                   cursor_.What(), field, count, std::uint64_t{count} * min_element_bytes,
                                   cursor_.Remaining()));
    return count;
  }
  ByteSpan Bytes(std::string_view field) { return cursor_.Take(ArrayLength(field, 1), field); }
  std::string String(std::string_view field) {
    const ByteSpan bytes = Bytes(field);
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
  }
  TimeNs Time(std::string_view field) { return rosbag1::DecodeTime(cursor_.Take(8, field)); }
  ByteSpan Fixed(std::size_t bytes, std::string_view field) { return cursor_.Take(bytes, field); }
  void Skip(std::size_t bytes, std::string_view field) { cursor_.Skip(bytes, field); }

  Header ReadHeader() {
    Header header;
    header.seq = Get<std::uint32_t>("header.seq");
    header.stamp_ns = Time("header.stamp");
    header.frame_id = String("header.frame_id");
    return header;
  }
  Eigen::Vector3d Vector3(std::string_view field) {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = Get<double>(field);
    return v;
  }
  /// geometry_msgs/Quaternion: x, y, z, w.
  Eigen::Quaterniond Quaternion(std::string_view field) {
    const Eigen::Vector3d xyz = Vector3(field);
    const double w = Get<double>(field);
    return Eigen::Quaterniond(w, xyz.x(), xyz.y(), xyz.z());
  }
  std::array<double, 9> Covariance9(std::string_view field) {
    std::array<double, 9> values;
    for (double& value : values) value = Get<double>(field);
    return values;
  }
  /// geometry_msgs/Pose or Transform (translation, then rotation) as an isometry.
  Eigen::Isometry3d Pose(std::string_view field) {
    const Eigen::Vector3d translation = Vector3(field);
    const Eigen::Quaterniond rotation = Quaternion(field);
    const double norm = rotation.norm();
    if (!std::isfinite(norm) || norm < 1e-6)
      throw InputError(fmt::format("{}: {} has a rotation quaternion of norm {} (expected a unit quaternion)",
                                   cursor_.What(), field, norm));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation.normalized().toRotationMatrix();
    pose.translation() = translation;
    return pose;
  }
  /// ROS 1 messages have no padding: bytes left over mean the bytes are not of this type.
  void ExpectEnd(std::string_view type) const {
    if (!cursor_.AtEnd())
      throw InputError(fmt::format("{}: {} bytes are left after the {} message (expected none)",
                                   cursor_.What(), cursor_.Remaining(), type));
  }

 private:
  ByteCursor cursor_;
};

StampedPose ReadTransformStamped(MessageReader& reader) {
  StampedPose pose;
  pose.header = reader.ReadHeader();
  pose.child_frame_id = reader.String("child_frame_id");
  pose.pose = reader.Pose("transform");
  return pose;
}

}  // namespace

PointCloud2 DecodePointCloud2(ByteSpan bytes, const std::string& what) {
  MessageReader reader(bytes, what);
  PointCloud2 msg;
  msg.header = reader.ReadHeader();
  msg.height = reader.Get<std::uint32_t>("height");
  msg.width = reader.Get<std::uint32_t>("width");
  msg.fields.resize(reader.ArrayLength("fields", kPointFieldMinBytes));
  for (PointField& field : msg.fields) {
    field.name = reader.String("fields.name");
    field.offset = reader.Get<std::uint32_t>("fields.offset");
    field.datatype = reader.Get<std::uint8_t>("fields.datatype");
    field.count = reader.Get<std::uint32_t>("fields.count");
  }
  msg.is_bigendian = reader.Get<std::uint8_t>("is_bigendian") != 0;
  msg.point_step = reader.Get<std::uint32_t>("point_step");
  msg.row_step = reader.Get<std::uint32_t>("row_step");
  const ByteSpan data = reader.Bytes("data");
  msg.data.assign(data.begin(), data.end());
  msg.is_dense = reader.Get<std::uint8_t>("is_dense") != 0;
  reader.ExpectEnd("sensor_msgs/PointCloud2");
  return msg;
}

Imu DecodeImu(ByteSpan bytes, const std::string& what) {
  MessageReader reader(bytes, what);
  Imu msg;
  msg.header = reader.ReadHeader();
  msg.orientation = reader.Quaternion("orientation");
  msg.orientation_covariance = reader.Covariance9("orientation_covariance");
  msg.angular_velocity = reader.Vector3("angular_velocity");
  msg.angular_velocity_covariance = reader.Covariance9("angular_velocity_covariance");
  msg.linear_acceleration = reader.Vector3("linear_acceleration");
  msg.linear_acceleration_covariance = reader.Covariance9("linear_acceleration_covariance");
  reader.ExpectEnd("sensor_msgs/Imu");
  return msg;
}

Packet DecodePacket(ByteSpan bytes, const std::string& what) {
  MessageReader reader(bytes, what);
  const ByteSpan buf = reader.Bytes("buf");
  reader.ExpectEnd("ouster_ros/PacketMsg");
  return Packet{{buf.begin(), buf.end()}};
}

String DecodeString(ByteSpan bytes, const std::string& what) {
  MessageReader reader(bytes, what);
  String msg{reader.String("data")};
  reader.ExpectEnd("std_msgs/String");
  return msg;
}

VelodyneScan DecodeVelodyneScan(ByteSpan bytes, const std::string& what) {
  MessageReader reader(bytes, what);
  VelodyneScan msg;
  msg.header = reader.ReadHeader();
  msg.packets.resize(reader.ArrayLength("packets", kVelodynePacketBytes));
  for (VelodynePacket& packet : msg.packets) {
    packet.stamp_ns = reader.Time("packets.stamp");
    const ByteSpan data = reader.Fixed(packet.data.size(), "packets.data");
    std::copy(data.begin(), data.end(), packet.data.begin());
  }
  reader.ExpectEnd("velodyne_msgs/VelodyneScan");
  return msg;
}

StampedPose DecodePoseStamped(ByteSpan bytes, const std::string& what) {
  MessageReader reader(bytes, what);
  StampedPose msg;
  msg.header = reader.ReadHeader();
  msg.pose = reader.Pose("pose");
  reader.ExpectEnd("geometry_msgs/PoseStamped");
  return msg;
}

StampedPose DecodeOdometry(ByteSpan bytes, const std::string& what) {
  constexpr std::size_t kCovarianceBytes = 36 * 8;
  constexpr std::size_t kTwistWithCovarianceBytes = 6 * 8 + kCovarianceBytes;
  MessageReader reader(bytes, what);
  StampedPose msg;
  msg.header = reader.ReadHeader();
  msg.child_frame_id = reader.String("child_frame_id");
  msg.pose = reader.Pose("pose.pose");
  reader.Skip(kCovarianceBytes, "pose.covariance");
  reader.Skip(kTwistWithCovarianceBytes, "twist");
  reader.ExpectEnd("nav_msgs/Odometry");
  return msg;
}

StampedPose DecodeTransformStamped(ByteSpan bytes, const std::string& what) {
  MessageReader reader(bytes, what);
  StampedPose msg = ReadTransformStamped(reader);
  reader.ExpectEnd("geometry_msgs/TransformStamped");
  return msg;
}

std::vector<StampedPose> DecodeTfMessage(ByteSpan bytes, const std::string& what) {
  MessageReader reader(bytes, what);
  std::vector<StampedPose> transforms(reader.ArrayLength("transforms", kTransformStampedMinBytes));
  for (StampedPose& transform : transforms) transform = ReadTransformStamped(reader);
  reader.ExpectEnd("tf2_msgs/TFMessage");
  return transforms;
}

}  // namespace pgff::loaders::msgs::ros1

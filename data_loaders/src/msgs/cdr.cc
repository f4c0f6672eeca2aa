// Field order from the ROS 2 .msg definitions (sensor_msgs, std_msgs, geometry_msgs, nav_msgs, tf2_msgs,
// velodyne_msgs); see cdr_definitions.cc for the text.
#include "msgs/cdr.h"

#include <fmt/format.h>

#include <cmath>

#include "msgs/cdr_stream.h"
#include "pgff/common/error.h"

namespace pgff::loaders::msgs::cdr {
namespace {

constexpr std::size_t kVelodynePacketBytes = 1206;
// Smallest encodings, for checking sequence counts against the bytes left.
constexpr std::size_t kMinPointFieldBytes = 4 + 4 + 1 + 4;  // "" name, offset, datatype, count
constexpr std::size_t kMinVelodynePacketBytes = 8 + kVelodynePacketBytes;
constexpr std::size_t kMinTransformStampedBytes = 8 + 4 + 4 + 7 * 8;  // stamp, 2 strings, 7 doubles

Header ReadHeader(CdrReader& in) {
  Header header;
  header.stamp_ns = in.ReadTime("header.stamp");
  header.frame_id = in.ReadString("header.frame_id");
  return header;
}

Eigen::Vector3d ReadVector3(CdrReader& in, const std::string& field) {
  const double x = in.Read<double>(field + ".x");
  const double y = in.Read<double>(field + ".y");
  const double z = in.Read<double>(field + ".z");
  return {x, y, z};
}

Eigen::Quaterniond ReadQuaternion(CdrReader& in, const std::string& field) {
  const double x = in.Read<double>(field + ".x");
  const double y = in.Read<double>(field + ".y");
  const double z = in.Read<double>(field + ".z");
  const double w = in.Read<double>(field + ".w");
  return Eigen::Quaterniond(w, x, y, z);
}

std::array<double, 9> ReadCovariance(CdrReader& in, const std::string& field) {
  std::array<double, 9> covariance{};
  for (double& value : covariance) value = in.Read<double>(field);
  return covariance;
}

// A pose's rotation must be a quaternion that can be normalized (an all-zero one is a common placeholder).
Eigen::Isometry3d ToPose(const Eigen::Vector3d& t, Eigen::Quaterniond q, const CdrReader& in,
                         std::string_view field) {
  const double norm = q.norm();
  if (!std::isfinite(norm) || norm < 1e-6 || !t.allFinite())
    throw InputError(fmt::format("{}: {} is not a valid pose (quaternion norm {}, translation [{}, {}, {}])",
                                 in.What(), field, norm, t.x(), t.y(), t.z()));
  q.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = t;
  return pose;
}

StampedPose ReadTransformStamped(CdrReader& in) {
  StampedPose out;
  out.header = ReadHeader(in);
  out.child_frame_id = in.ReadString("child_frame_id");
  const Eigen::Vector3d translation = ReadVector3(in, "transform.translation");
  const Eigen::Quaterniond rotation = ReadQuaternion(in, "transform.rotation");
  out.pose = ToPose(translation, rotation, in, "transform");
  return out;
}

void WriteHeader(CdrWriter& out, const Header& header) {
  out.WriteTime(header.stamp_ns);
  out.WriteString(header.frame_id);
}

void WriteVector3(CdrWriter& out, const Eigen::Vector3d& v) {
  out.Write(v.x());
  out.Write(v.y());
  out.Write(v.z());
}

void WriteQuaternion(CdrWriter& out, const Eigen::Quaterniond& q) {
  out.Write(q.x());
  out.Write(q.y());
  out.Write(q.z());
  out.Write(q.w());
}

}  // namespace

PointCloud2 DecodePointCloud2(ByteSpan bytes, const std::string& what) {
  CdrReader in(bytes, what);
  PointCloud2 msg;
  msg.header = ReadHeader(in);
  msg.height = in.Read<std::uint32_t>("height");
  msg.width = in.Read<std::uint32_t>("width");
  const std::uint32_t field_count = in.ReadSequenceLength("fields", kMinPointFieldBytes);
  msg.fields.resize(field_count);
  for (PointField& field : msg.fields) {
    field.name = in.ReadString("fields.name");
    field.offset = in.Read<std::uint32_t>("fields.offset");
    field.datatype = in.Read<std::uint8_t>("fields.datatype");
    field.count = in.Read<std::uint32_t>("fields.count");
  }
  msg.is_bigendian = in.ReadBool("is_bigendian");
  msg.point_step = in.Read<std::uint32_t>("point_step");
  msg.row_step = in.Read<std::uint32_t>("row_step");
  const ByteSpan data = in.ReadByteSequence("data");
  msg.data.assign(data.begin(), data.end());
  msg.is_dense = in.ReadBool("is_dense");
  return msg;
}

Imu DecodeImu(ByteSpan bytes, const std::string& what) {
  CdrReader in(bytes, what);
  Imu msg;
  msg.header = ReadHeader(in);
  msg.orientation = ReadQuaternion(in, "orientation");  // kept raw: all zeros means "no orientation"
  msg.orientation_covariance = ReadCovariance(in, "orientation_covariance");
  msg.angular_velocity = ReadVector3(in, "angular_velocity");
  msg.angular_velocity_covariance = ReadCovariance(in, "angular_velocity_covariance");
  msg.linear_acceleration = ReadVector3(in, "linear_acceleration");
  msg.linear_acceleration_covariance = ReadCovariance(in, "linear_acceleration_covariance");
  return msg;
}

Packet DecodePacket(ByteSpan bytes, const std::string& what) {
  CdrReader in(bytes, what);
  const ByteSpan buf = in.ReadByteSequence("buf");
  return Packet{std::vector<std::uint8_t>(buf.begin(), buf.end())};
}

String DecodeString(ByteSpan bytes, const std::string& what) {
  CdrReader in(bytes, what);
  return String{in.ReadString("data")};
}

VelodyneScan DecodeVelodyneScan(ByteSpan bytes, const std::string& what) {
  CdrReader in(bytes, what);
  VelodyneScan msg;
  msg.header = ReadHeader(in);
  const std::uint32_t count = in.ReadSequenceLength("packets", kMinVelodynePacketBytes);
  msg.packets.resize(count);
  for (VelodynePacket& packet : msg.packets) {
    packet.stamp_ns = in.ReadTime("packets.stamp");
    const ByteSpan data = in.ReadBytes(kVelodynePacketBytes, "packets.data");
    std::copy(data.begin(), data.end(), packet.data.begin());
  }
  return msg;
}

StampedPose DecodePoseStamped(ByteSpan bytes, const std::string& what) {
  CdrReader in(bytes, what);
  StampedPose out;
  out.header = ReadHeader(in);
  const Eigen::Vector3d position = ReadVector3(in, "pose.position");
  const Eigen::Quaterniond orientation = ReadQuaternion(in, "pose.orientation");
  out.pose = ToPose(position, orientation, in, "pose");
  return out;
}

StampedPose DecodeOdometry(ByteSpan bytes, const std::string& what) {
  CdrReader in(bytes, what);
  StampedPose out;
  out.header = ReadHeader(in);
  out.child_frame_id = in.ReadString("child_frame_id");
  const Eigen::Vector3d position = ReadVector3(in, "pose.pose.position");
  const Eigen::Quaterniond orientation = ReadQuaternion(in, "pose.pose.orientation");
  out.pose = ToPose(position, orientation, in, "pose.pose");
  return out;  // pose.covariance and twist are not used
}

StampedPose DecodeTransformStamped(ByteSpan bytes, const std::string& what) {
  CdrReader in(bytes, what);
  return ReadTransformStamped(in);
}

std::vector<StampedPose> DecodeTfMessage(ByteSpan bytes, const std::string& what) {
  CdrReader in(bytes, what);
  const std::uint32_t count = in.ReadSequenceLength("transforms", kMinTransformStampedBytes);
  std::vector<StampedPose> out;
  out.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i) out.push_back(ReadTransformStamped(in));
  return out;
}

std::vector<std::uint8_t> Encode(const PointCloud2& msg) {
  CdrWriter out;
  WriteHeader(out, msg.header);
  out.Write(msg.height);
  out.Write(msg.width);
  out.WriteSequenceLength(msg.fields.size());
  for (const PointField& field : msg.fields) {
    out.WriteString(field.name);
    out.Write(field.offset);
    out.Write(field.datatype);
    out.Write(field.count);
  }
  out.WriteBool(msg.is_bigendian);
  out.Write(msg.point_step);
  out.Write(msg.row_step);
  out.WriteByteSequence(msg.data);
  out.WriteBool(msg.is_dense);
  return out.Finish();
}

std::vector<std::uint8_t> Encode(const Imu& msg) {
  CdrWriter out;
  WriteHeader(out, msg.header);
  WriteQuaternion(out, msg.orientation);
  for (const double value : msg.orientation_covariance) out.Write(value);
  WriteVector3(out, msg.angular_velocity);
  for (const double value : msg.angular_velocity_covariance) out.Write(value);
  WriteVector3(out, msg.linear_acceleration);
  for (const double value : msg.linear_acceleration_covariance) out.Write(value);
  return out.Finish();
}

std::vector<std::uint8_t> EncodePoseStamped(const StampedPose& msg) {
  CdrWriter out;
  WriteHeader(out, msg.header);
  WriteVector3(out, msg.pose.translation());
  WriteQuaternion(out, Eigen::Quaterniond(msg.pose.rotation()));
  return out.Finish();
}

}  // namespace pgff::loaders::msgs::cdr

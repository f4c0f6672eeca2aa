// Type names -> MessageKind, and decoding by the topic's serialization (decode.h).
#include "msgs/decode.h"

#include <array>
#include <utility>

#include "msgs/cdr.h"
#include "msgs/ros1_serialization.h"

namespace pgff::loaders::msgs {

namespace {

// ROS 1 spelling; the ROS 2 spelling inserts "/msg/" after the package.
constexpr std::array<std::pair<MessageKind, std::string_view>, 9> kTypes = {{
    {MessageKind::kPointCloud2, "sensor_msgs/PointCloud2"},
    {MessageKind::kImu, "sensor_msgs/Imu"},
    {MessageKind::kOusterPacket, "ouster_ros/PacketMsg"},
    {MessageKind::kString, "std_msgs/String"},
    {MessageKind::kVelodyneScan, "velodyne_msgs/VelodyneScan"},
    {MessageKind::kPoseStamped, "geometry_msgs/PoseStamped"},
    {MessageKind::kOdometry, "nav_msgs/Odometry"},
    {MessageKind::kTransformStamped, "geometry_msgs/TransformStamped"},
    {MessageKind::kTfMessage, "tf2_msgs/TFMessage"},
}};

// "pkg/msg/Name" -> "pkg/Name"; other spellings unchanged.
std::string_view Ros1Spelling(std::string_view type, std::string& storage) {
  const std::size_t slash = type.find('/');
  if (slash == std::string_view::npos || type.substr(slash, 5) != "/msg/") return type;
  storage = std::string(type.substr(0, slash)) + "/" + std::string(type.substr(slash + 5));
  return storage;
}

bool IsCdr(const LogTopic& topic) {
  return topic.serialization == Serialization::kCdr;
}

}  // namespace

MessageKind KindOfType(std::string_view type) {
  std::string storage;
  const std::string_view ros1 = Ros1Spelling(type, storage);
  for (const auto& [kind, name] : kTypes) {
    if (name == ros1) return kind;
  }
  // ouster_sensor_msgs/PacketMsg (ouster-ros 0.10+) has the same layout.
  if (ros1 == "ouster_sensor_msgs/PacketMsg") return MessageKind::kOusterPacket;
  return MessageKind::kUnknown;
}

std::string_view TypeName(MessageKind kind) {
  for (const auto& [k, name] : kTypes) {
    if (k == kind) return name;
  }
  return "unknown";
}

bool IsPoseKind(MessageKind kind) {
  return kind == MessageKind::kPoseStamped || kind == MessageKind::kOdometry ||
         kind == MessageKind::kTransformStamped || kind == MessageKind::kTfMessage;
}

PointCloud2 DecodePointCloud2(const LogTopic& topic, ByteSpan bytes, const std::string& what) {
  return IsCdr(topic) ? cdr::DecodePointCloud2(bytes, what) : ros1::DecodePointCloud2(bytes, what);
}

Imu DecodeImu(const LogTopic& topic, ByteSpan bytes, const std::string& what) {
  return IsCdr(topic) ? cdr::DecodeImu(bytes, what) : ros1::DecodeImu(bytes, what);
}

Packet DecodePacket(const LogTopic& topic, ByteSpan bytes, const std::string& what) {
  return IsCdr(topic) ? cdr::DecodePacket(bytes, what) : ros1::DecodePacket(bytes, what);
}

String DecodeString(const LogTopic& topic, ByteSpan bytes, const std::string& what) {
  return IsCdr(topic) ? cdr::DecodeString(bytes, what) : ros1::DecodeString(bytes, what);
}

VelodyneScan DecodeVelodyneScan(const LogTopic& topic, ByteSpan bytes, const std::string& what) {
  return IsCdr(topic) ? cdr::DecodeVelodyneScan(bytes, what) : ros1::DecodeVelodyneScan(bytes, what);
}

std::vector<StampedPose> DecodePoses(const LogTopic& topic, ByteSpan bytes, const std::string& what) {
  const bool cdr = IsCdr(topic);
  switch (KindOfType(topic.type)) {
    case MessageKind::kPoseStamped:
      return {cdr ? cdr::DecodePoseStamped(bytes, what) : ros1::DecodePoseStamped(bytes, what)};
    case MessageKind::kOdometry:
      return {cdr ? cdr::DecodeOdometry(bytes, what) : ros1::DecodeOdometry(bytes, what)};
    case MessageKind::kTransformStamped:
      return {cdr ? cdr::DecodeTransformStamped(bytes, what) : ros1::DecodeTransformStamped(bytes, what)};
    case MessageKind::kTfMessage:
      return cdr ? cdr::DecodeTfMessage(bytes, what) : ros1::DecodeTfMessage(bytes, what);
    default:
      throw InputError(
          fmt::format("{}: topic {} of type {} holds no poses (expected geometry_msgs/PoseStamped, "
                      "nav_msgs/Odometry, geometry_msgs/TransformStamped or tf2_msgs/TFMessage)",
                      what, topic.name, topic.type));
  }
}

}  // namespace pgff::loaders::msgs

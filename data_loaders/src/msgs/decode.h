// Which of the messages in ros_messages.h a topic carries, from its type name in either spelling
// ("sensor_msgs/PointCloud2" or "sensor_msgs/msg/PointCloud2"), and decoding by the topic's
// serialization.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "bag/byte_span.h"
#include "bag/log_reader.h"
#include "msgs/ros_messages.h"

namespace pgff::loaders::msgs {

enum class MessageKind {
  kUnknown,
  kPointCloud2,
  kImu,
  kOusterPacket,
  kString,
  kVelodyneScan,
  kPoseStamped,
  kOdometry,
  kTransformStamped,
  kTfMessage
};

/// The kind of a type name; kUnknown for types pgff does not decode (they are still listed by inspect).
MessageKind KindOfType(std::string_view type);
/// "ROS 1 name" of the kind ("sensor_msgs/PointCloud2").
std::string_view TypeName(MessageKind kind);
/// True for the kinds a trajectory can be read from (PoseStamped, Odometry, TransformStamped, TFMessage).
bool IsPoseKind(MessageKind kind);

PointCloud2 DecodePointCloud2(const LogTopic& topic, ByteSpan bytes, const std::string& what);
Imu DecodeImu(const LogTopic& topic, ByteSpan bytes, const std::string& what);
Packet DecodePacket(const LogTopic& topic, ByteSpan bytes, const std::string& what);
String DecodeString(const LogTopic& topic, ByteSpan bytes, const std::string& what);
VelodyneScan DecodeVelodyneScan(const LogTopic& topic, ByteSpan bytes, const std::string& what);
/// Every pose a pose-kind message holds (one, or one per transform of a TFMessage).
std::vector<StampedPose> DecodePoses(const LogTopic& topic, ByteSpan bytes, const std::string& what);

}  // namespace pgff::loaders::msgs

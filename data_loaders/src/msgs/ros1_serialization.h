// ROS 1 serialization (little-endian, no padding, uint32 length before strings and arrays; time = uint32
// sec + uint32 nsec) of the messages in ros_messages.h. Decoders throw InputError naming `what` (file and
// message index), the field and what was expected; they never read out of bounds and never allocate more
// than the buffer can hold (an array length is checked against the bytes left before reserving).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bag/byte_span.h"
#include "msgs/ros_messages.h"

namespace pgff::loaders::msgs::ros1 {

/// The md5sums of the types below as ROS 1 writes them in connection records (checked by the bag reader).
/// Empty for a type not listed here.
std::string KnownMd5(const std::string& type);

PointCloud2 DecodePointCloud2(ByteSpan bytes, const std::string& what);
Imu DecodeImu(ByteSpan bytes, const std::string& what);
Packet DecodePacket(ByteSpan bytes, const std::string& what);  // ouster_ros/PacketMsg
String DecodeString(ByteSpan bytes, const std::string& what);
VelodyneScan DecodeVelodyneScan(ByteSpan bytes, const std::string& what);
StampedPose DecodePoseStamped(ByteSpan bytes, const std::string& what);
StampedPose DecodeOdometry(ByteSpan bytes, const std::string& what);  // nav_msgs/Odometry (pose.pose)
StampedPose DecodeTransformStamped(ByteSpan bytes, const std::string& what);
std::vector<StampedPose> DecodeTfMessage(ByteSpan bytes, const std::string& what);

// Encoders (the simulator's export and the tests).
std::vector<std::uint8_t> Encode(const PointCloud2& msg);
std::vector<std::uint8_t> Encode(const Imu& msg);
std::vector<std::uint8_t> EncodePoseStamped(const StampedPose& msg);

/// The full message definitions (as `gendeps --cat` prints them, for connection records) of the types
/// the encoders write.
std::string Definition(const std::string& type);

}  // namespace pgff::loaders::msgs::ros1

// CDR serialization of ROS 2 messages (XCDR1 as rmw_fastrtps writes it: a 4-byte encapsulation header
// 00 01 = little-endian / 00 00 = big-endian, then each primitive aligned to its size from the end of the
// header; strings = uint32 length including the NUL + bytes + NUL; sequences = uint32 count + elements;
// builtin_interfaces/Time = int32 sec + uint32 nanosec) of the messages in ros_messages.h. The same
// contract as ros1_serialization.h: InputError naming `what`, bounds checked, no allocation from an
// unchecked length.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bag/byte_span.h"
#include "msgs/ros_messages.h"

namespace pgff::loaders::msgs::cdr {

PointCloud2 DecodePointCloud2(ByteSpan bytes, const std::string& what);
Imu DecodeImu(ByteSpan bytes, const std::string& what);
Packet DecodePacket(ByteSpan bytes, const std::string& what);  // a message of one uint8[] field
String DecodeString(ByteSpan bytes, const std::string& what);
VelodyneScan DecodeVelodyneScan(ByteSpan bytes, const std::string& what);
StampedPose DecodePoseStamped(ByteSpan bytes, const std::string& what);
StampedPose DecodeOdometry(ByteSpan bytes, const std::string& what);
StampedPose DecodeTransformStamped(ByteSpan bytes, const std::string& what);
std::vector<StampedPose> DecodeTfMessage(ByteSpan bytes, const std::string& what);

// Encoders (little-endian), for the simulator's export and the tests.
std::vector<std::uint8_t> Encode(const PointCloud2& msg);
std::vector<std::uint8_t> Encode(const Imu& msg);
std::vector<std::uint8_t> EncodePoseStamped(const StampedPose& msg);

/// The ros2msg definition text (MCAP schema "ros2msg" encoding) of the types the encoders write.
std::string Definition(const std::string& type);

}  // namespace pgff::loaders::msgs::cdr

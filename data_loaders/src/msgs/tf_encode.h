// tf2_msgs/TFMessage encoders in both serializations: the simulator's log export writes its IMU-LiDAR
// extrinsic on /tf_static, as a robot's static transform publisher would.
#pragma once

#include <cstdint>
#include <vector>

#include "msgs/ros_messages.h"

namespace pgff::loaders::msgs {

/// md5sum of tf2_msgs/TFMessage (ROS 1 connection record).
inline constexpr const char* kTfMessageMd5 = "94810edda583a504dfda3829e70d7eec";

std::vector<std::uint8_t> EncodeTfMessageRos1(const std::vector<StampedPose>& transforms);
std::vector<std::uint8_t> EncodeTfMessageCdr(const std::vector<StampedPose>& transforms);
/// The message definitions (ROS 1 full text with dependencies; ROS 2 ros2msg).
const char* TfMessageDefinitionRos1();
const char* TfMessageDefinitionRos2();

}  // namespace pgff::loaders::msgs

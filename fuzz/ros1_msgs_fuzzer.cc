// The message decoders of ROS 1 serialization (little-endian, no alignment): the first byte picks the type
// (PointCloud2 then also through ToScan, VelodyneScan through the Velodyne decoder), the rest is the message.
#include <array>

#include "decode_message.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::array<const char*, 9> kTypes = {"sensor_msgs/PointCloud2", "sensor_msgs/Imu", "ouster_ros/PacketMsg", "std_msgs/String",
    "velodyne_msgs/VelodyneScan", "geometry_msgs/PoseStamped", "nav_msgs/Odometry",
    "geometry_msgs/TransformStamped", "tf2_msgs/TFMessage"};
  if (size < 1) return 0;
  pgff::loaders::LogTopic topic;
  topic.type = kTypes[data[0] % kTypes.size()];
  topic.serialization = pgff::loaders::Serialization::kRos1;
  pgff::fuzz::ExpectOnlyInputErrors(
      [&] { pgff::fuzz::DecodeMessage(topic, pgff::loaders::ByteSpan(data + 1, size - 1), "message"); });
  return 0;
}

// The message decoders of CDR (XCDR1, either byte order, 4-byte encapsulation header): the first byte picks the type
// (PointCloud2 then also through ToScan, VelodyneScan through the Velodyne decoder), the rest is the message.
#include <array>

#include "decode_message.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::array<const char*, 9> kTypes = {"sensor_msgs/msg/PointCloud2", "sensor_msgs/msg/Imu", "ouster_sensor_msgs/msg/PacketMsg",
    "std_msgs/msg/String", "velodyne_msgs/msg/VelodyneScan", "geometry_msgs/msg/PoseStamped",
    "nav_msgs/msg/Odometry", "geometry_msgs/msg/TransformStamped", "tf2_msgs/msg/TFMessage"};
  if (size < 1) return 0;
  pgff::loaders::LogTopic topic;
  topic.type = kTypes[data[0] % kTypes.size()];
  topic.serialization = pgff::loaders::Serialization::kCdr;
  pgff::fuzz::ExpectOnlyInputErrors(
      [&] { pgff::fuzz::DecodeMessage(topic, pgff::loaders::ByteSpan(data + 1, size - 1), "message"); });
  return 0;
}

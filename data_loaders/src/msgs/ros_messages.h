// The ROS messages pgff reads from logs, as plain structs independent of the serialization (ROS 1 or
// CDR). Field names follow the .msg definitions. Decoders: msgs/ros1_serialization.h, msgs/cdr.h; the
// dispatch by topic type: msgs/decode.h.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pgff/common/time.h"

namespace pgff::loaders::msgs {

/// std_msgs/Header (ROS 1 has seq; ROS 2 does not: 0).
struct Header {
  std::uint32_t seq = 0;
  TimeNs stamp_ns = 0;  ///< sec * 1e9 + nsec
  std::string frame_id;
};

/// A frame id as tf2 names it: without the leading '/' that tf (ROS 1) allowed ("/base_link" = "base_link").
inline std::string TfFrameName(const std::string& frame_id) {
  return !frame_id.empty() && frame_id[0] == '/' ? frame_id.substr(1) : frame_id;
}

/// sensor_msgs/PointField datatypes.
enum class PointFieldType : std::uint8_t {
  kInt8 = 1,
  kUint8 = 2,
  kInt16 = 3,
  kUint16 = 4,
  kInt32 = 5,
  kUint32 = 6,
  kFloat32 = 7,
  kFloat64 = 8
};

struct PointField {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;  ///< PointFieldType value (kept raw: a bad value is reported by the user of it)
  std::uint32_t count = 1;
};

struct PointCloud2 {
  Header header;
  std::uint32_t height = 0, width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0, row_step = 0;
  std::vector<std::uint8_t> data;
  bool is_dense = false;
};

struct Imu {
  Header header;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  std::array<double, 9> orientation_covariance{};
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s
  std::array<double, 9> angular_velocity_covariance{};
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  ///< m/s^2
  std::array<double, 9> linear_acceleration_covariance{};
};

/// ouster_ros/PacketMsg (uint8[] buf) and any other "bytes only" packet message.
struct Packet {
  std::vector<std::uint8_t> buf;
};

/// std_msgs/String (the Ouster metadata topic carries the sensor's JSON).
struct String {
  std::string data;
};

/// velodyne_msgs/VelodynePacket: time stamp + uint8[1206] data.
struct VelodynePacket {
  TimeNs stamp_ns = 0;
  std::array<std::uint8_t, 1206> data{};
};

/// velodyne_msgs/VelodyneScan.
struct VelodyneScan {
  Header header;
  std::vector<VelodynePacket> packets;
};

/// geometry_msgs/PoseStamped, nav_msgs/Odometry (pose.pose), geometry_msgs/TransformStamped; for
/// tf2_msgs/TFMessage one entry per transform.
struct StampedPose {
  Header header;
  std::string child_frame_id;  ///< Odometry / TransformStamped ("" for PoseStamped)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

}  // namespace pgff::loaders::msgs

// ROS 1 encoders of the messages pgff exports, the md5sums of the types it decodes and the message
// definitions written into connection records.
#include <fmt/format.h>

#include <cstring>
#include <map>

#include "bag/rosbag1_records.h"
#include "msgs/ros1_serialization.h"

namespace pgff::loaders::msgs::ros1 {
namespace {

class MessageWriter {
 public:
  template <typename T>
  void Put(T value) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
    out_.insert(out_.end(), bytes, bytes + sizeof(T));
  }
  void Bytes(const std::uint8_t* data, std::size_t size) {
    Put(static_cast<std::uint32_t>(size));
    out_.insert(out_.end(), data, data + size);
  }
  void String(const std::string& text) {
    Bytes(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  }
  void Header(const msgs::Header& header) {
    Put(header.seq);
    Put(rosbag1::EncodeTime(header.stamp_ns, "header.stamp"));
    String(header.frame_id);
  }
  void Vector3(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) Put(v[i]);
  }
  void Quaternion(const Eigen::Quaterniond& q) {
    Put(q.x());
    Put(q.y());
    Put(q.z());
    Put(q.w());
  }
  void Covariance9(const std::array<double, 9>& values) {
    for (const double value : values) Put(value);
  }
  std::vector<std::uint8_t> Take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
};

// The field lines of the .msg files (comments left out: they are not part of the type, and the md5sum
// is computed without them), concatenated as `gendeps --cat` does: the type's text, then for each
// dependency a line of 80 '=', "MSG: <type>" and its text.
constexpr const char* kHeaderMsg = "uint32 seq\ntime stamp\nstring frame_id\n";
constexpr const char* kPointFieldMsg =
    "uint8 INT8    = 1\nuint8 UINT8   = 2\nuint8 INT16   = 3\nuint8 UINT16  = 4\nuint8 INT32   = 5\n"
    "uint8 UINT32  = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n\nstring name\nuint32 offset\nuint8  datatype\n"
    "uint32 count\n";
constexpr const char* kPointCloud2Msg =
    "Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool    is_bigendian\nuint32  "
    "point_step\n"
    "uint32  row_step\nuint8[] data\nbool is_dense\n";
constexpr const char* kImuMsg =
    "Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
    "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
    "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n";
constexpr const char* kQuaternionMsg = "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";
constexpr const char* kVector3Msg = "float64 x\nfloat64 y\nfloat64 z\n";
constexpr const char* kPoseStampedMsg = "Header header\nPose pose\n";
constexpr const char* kPoseMsg = "Point position\nQuaternion orientation\n";

std::string Concatenate(const char* text, std::initializer_list<std::pair<const char*, const char*>> deps) {
  std::string out = text;
  for (const auto& [type, dep_text] : deps)
    out += fmt::format("\n{}\nMSG: {}\n{}", std::string(80, '='), type, dep_text);
  return out;
}

}  // namespace

std::string KnownMd5(const std::string& type) {
  // Checked against genmsg's md5 of each definition (the text with dependency types replaced by their md5).
  static const std::map<std::string, std::string> kMd5 = {
      {"sensor_msgs/PointCloud2", "1158d486dd51d683ce2f1be655c3c181"},
      {"sensor_msgs/Imu", "6a62c6daae103f4ff57a132d6f95cec2"},
      {"std_msgs/String", "992ce8a1687cec8c8bd883ec73ca41d1"},
      {"ouster_ros/PacketMsg", "4f7b5949e76f86d01e96b0e33ba9b5e3"},
      {"velodyne_msgs/VelodyneScan", "50804fc9533a0e579e6322c04ae70566"},
      {"geometry_msgs/PoseStamped", "d3812c3cbc69362b77dc0b19b345f8f5"},
      {"nav_msgs/Odometry", "cd5e73d190d741a2f92e81eda573aca7"},
      {"geometry_msgs/TransformStamped", "b5764a33bfeb3588febc2682852579b0"},
      {"tf2_msgs/TFMessage", "94810edda583a504dfda3829e70d7eec"},
  };
  const auto found = kMd5.find(type);
  return found == kMd5.end() ? std::string() : found->second;
}

std::string Definition(const std::string& type) {
  if (type == "sensor_msgs/PointCloud2")
    return Concatenate(kPointCloud2Msg,
                       {{"std_msgs/Header", kHeaderMsg}, {"sensor_msgs/PointField", kPointFieldMsg}});
  if (type == "sensor_msgs/Imu")
    return Concatenate(kImuMsg, {{"std_msgs/Header", kHeaderMsg},
                                 {"geometry_msgs/Quaternion", kQuaternionMsg},
                                 {"geometry_msgs/Vector3", kVector3Msg}});
  if (type == "geometry_msgs/PoseStamped")
    return Concatenate(kPoseStampedMsg, {{"std_msgs/Header", kHeaderMsg},
                                         {"geometry_msgs/Pose", kPoseMsg},
                                         {"geometry_msgs/Point", kVector3Msg},
                                         {"geometry_msgs/Quaternion", kQuaternionMsg}});
  return {};
}

std::vector<std::uint8_t> Encode(const PointCloud2& msg) {
  MessageWriter writer;
  writer.Header(msg.header);
  writer.Put(msg.height);
  writer.Put(msg.width);
  writer.Put(static_cast<std::uint32_t>(msg.fields.size()));
  for (const PointField& field : msg.fields) {
    writer.String(field.name);
    writer.Put(field.offset);
    writer.Put(field.datatype);
    writer.Put(field.count);
  }
  writer.Put(static_cast<std::uint8_t>(msg.is_bigendian));
  writer.Put(msg.point_step);
  writer.Put(msg.row_step);
  writer.Bytes(msg.data.data(), msg.data.size());
  writer.Put(static_cast<std::uint8_t>(msg.is_dense));
  return writer.Take();
}

std::vector<std::uint8_t> Encode(const Imu& msg) {
  MessageWriter writer;
  writer.Header(msg.header);
  writer.Quaternion(msg.orientation);
  writer.Covariance9(msg.orientation_covariance);
  writer.Vector3(msg.angular_velocity);
  writer.Covariance9(msg.angular_velocity_covariance);
  writer.Vector3(msg.linear_acceleration);
  writer.Covariance9(msg.linear_acceleration_covariance);
  return writer.Take();
}

std::vector<std::uint8_t> EncodePoseStamped(const StampedPose& msg) {
  MessageWriter writer;
  writer.Header(msg.header);
  writer.Vector3(msg.pose.translation());
  writer.Quaternion(Eigen::Quaterniond(msg.pose.rotation()));
  return writer.Take();
}

}  // namespace pgff::loaders::msgs::ros1

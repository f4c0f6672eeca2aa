// ros2msg schema texts (the MCAP "ros2msg" schema encoding, as rosbag2's message definition cache writes
// it): the type's .msg text, then each dependency after a line of 80 '=' and "MSG: package/Type". Comments
// and constants of the upstream .msg files are left out; the fields are those of the ROS 2 definitions.
#include <fmt/format.h>

#include <map>
#include <string_view>

#include "msgs/cdr.h"
#include "pgff/common/error.h"

namespace pgff::loaders::msgs::cdr {
namespace {

constexpr std::string_view kSeparator =
    "================================================================================\n";

const std::map<std::string_view, std::string_view>& Bodies() {
  static const std::map<std::string_view, std::string_view> bodies = {
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
      {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n"},
      {"geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n"},
      {"sensor_msgs/PointField",
       "uint8 INT8    = 1\nuint8 UINT8   = 2\nuint8 INT16   = 3\nuint8 UINT16  = 4\nuint8 INT32   = 5\n"
       "uint8 UINT32  = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n\n"
       "string name\nuint32 offset\nuint8  datatype\nuint32 count\n"},
      {"sensor_msgs/PointCloud2",
       "std_msgs/Header header\n\nuint32 height\nuint32 width\n\nPointField[] fields\n\nbool    "
       "is_bigendian\n"
       "uint32  point_step\nuint32  row_step\nuint8[] data\n\nbool is_dense\n"},
      {"sensor_msgs/Imu",
       "std_msgs/Header header\n\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n\n"
       "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n\n"
       "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n"},
  };
  return bodies;
}

// Dependencies in the order they first appear (depth first), as the ROS tools list them.
const std::map<std::string_view, std::vector<std::string_view>>& Dependencies() {
  static const std::map<std::string_view, std::vector<std::string_view>> dependencies = {
      {"sensor_msgs/PointCloud2", {"std_msgs/Header", "builtin_interfaces/Time", "sensor_msgs/PointField"}},
      {"sensor_msgs/Imu",
       {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Quaternion", "geometry_msgs/Vector3"}},
      {"geometry_msgs/PoseStamped",
       {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Pose", "geometry_msgs/Point",
        "geometry_msgs/Quaternion"}},
  };
  return dependencies;
}

// "sensor_msgs/msg/Imu" -> "sensor_msgs/Imu".
std::string WithoutMsg(const std::string& type) {
  const std::size_t at = type.find("/msg/");
  return at == std::string::npos ? type : type.substr(0, at) + type.substr(at + 4);
}

}  // namespace

std::string Definition(const std::string& type) {
  const std::string name = WithoutMsg(type);
  const auto dependencies = Dependencies().find(name);
  if (dependencies == Dependencies().end())
    throw InputError(
        fmt::format("no ros2msg definition for type \"{}\" (known: sensor_msgs/msg/PointCloud2, "
                    "sensor_msgs/msg/Imu, geometry_msgs/msg/PoseStamped)",
                    type));
  std::string text(Bodies().at(name));
  for (const std::string_view dependency : dependencies->second)
    text += fmt::format("{}MSG: {}\n{}", kSeparator, dependency, Bodies().at(dependency));
  return text;
}

}  // namespace pgff::loaders::msgs::cdr

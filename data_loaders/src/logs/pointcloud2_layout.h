// The byte layout of a sensor_msgs/PointCloud2
// (http://docs.ros.org/en/api/sensor_msgs/html/msg/PointField.html): checked once per message so that every
// later read of a field of a point is in bounds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "msgs/ros_messages.h"

namespace pgff::loaders {

/// Bytes of one element of a PointField datatype (1..8); 0 for any other value.
std::size_t PointFieldSize(std::uint8_t datatype);
/// "float32", "uint16", ...; "datatype N" for a value outside 1..8.
std::string PointFieldTypeName(std::uint8_t datatype);
bool IsFloatType(msgs::PointFieldType type);

/// Throws InputError naming `what` (file + message index + topic) and the field unless: every field has
/// datatype 1..8, count >= 1 and offset + size * count <= point_step; point_step > 0 if there are points;
/// point_step * width <= row_step; row_step * height <= data.size(). The last is "<=" rather than "==": rviz
/// and pcl::fromROSMsg read height rows of row_step bytes and ignore bytes after them, so a reader that
/// refused them would refuse logs those tools display; a shorter buffer is a truncated message and an error.
void CheckPointCloud2Layout(const msgs::PointCloud2& cloud, const std::string& what);

/// One field, located: element 0 of it (count > 1 keeps the first element).
struct FieldAccess {
  std::string name;
  std::uint32_t offset = 0;  ///< bytes from the start of the point
  msgs::PointFieldType type = msgs::PointFieldType::kFloat32;
  std::size_t size = 4;  ///< bytes
};

/// The first field whose name is one of `names`, in the order of `names`; nullopt if none. The cloud must
/// have passed CheckPointCloud2Layout.
std::optional<FieldAccess> FindField(const msgs::PointCloud2& cloud, const std::vector<std::string>& names);

/// The value of `field` in the point starting at `point` (at least point_step bytes, checked by the
/// layout), as a double (exact for every PointField type but float64 itself), swapping bytes when the
/// cloud is big-endian.
double ReadFieldValue(const std::uint8_t* point, const FieldAccess& field, bool big_endian);

/// Visits every point as (row-major index, pointer to its first byte). Requires a checked layout.
template <typename Visit>
void ForEachPoint(const msgs::PointCloud2& cloud, Visit&& visit) {
  if (cloud.width == 0) return;
  std::size_t index = 0;
  for (std::size_t row = 0; row < cloud.height; ++row) {
    const std::uint8_t* row_start = cloud.data.data() + row * std::size_t{cloud.row_step};
    for (std::size_t col = 0; col < cloud.width; ++col) visit(index++, row_start + col * cloud.point_step);
  }
}

}  // namespace pgff::loaders

// Hand-built sensor_msgs/PointCloud2 messages for the decoder tests: fields at given offsets and types,
// values written in the cloud's byte order, optional padding after each row.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "msgs/ros_messages.h"

namespace pgff::loaders::test {

struct FieldSpec {
  std::string name;
  msgs::PointFieldType type;
  std::uint32_t offset;
};

class CloudBuilder {
 public:
  CloudBuilder(std::vector<FieldSpec> fields, std::uint32_t point_step, bool big_endian = false);

  /// One value per field, in the order of the fields, converted to the field's type.
  CloudBuilder& Point(const std::vector<double>& values);
  /// width = points / height; row_step = width * point_step + row_padding.
  msgs::PointCloud2 Build(std::int64_t header_stamp_ns, std::uint32_t height = 1,
                          std::uint32_t row_padding = 0) const;

 private:
  std::vector<FieldSpec> fields_;
  std::uint32_t point_step_;
  bool big_endian_;
  std::vector<std::vector<std::uint8_t>> points_;
};

}  // namespace pgff::loaders::test

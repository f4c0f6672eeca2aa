#include "pointcloud2_builder.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace pgff::loaders::test {

namespace {

using msgs::PointFieldType;

template <typename T>
std::size_t Write(std::uint8_t* out, double value) {
  const T typed = static_cast<T>(value);
  std::memcpy(out, &typed, sizeof(T));
  return sizeof(T);
}

std::size_t WriteAs(PointFieldType type, std::uint8_t* out, double value) {
  switch (type) {
    case PointFieldType::kInt8:
      return Write<std::int8_t>(out, value);
    case PointFieldType::kUint8:
      return Write<std::uint8_t>(out, value);
    case PointFieldType::kInt16:
      return Write<std::int16_t>(out, value);
    case PointFieldType::kUint16:
      return Write<std::uint16_t>(out, value);
    case PointFieldType::kInt32:
      return Write<std::int32_t>(out, value);
    case PointFieldType::kUint32:
      return Write<std::uint32_t>(out, value);
    case PointFieldType::kFloat32:
      return Write<float>(out, value);
    case PointFieldType::kFloat64:
      return Write<double>(out, value);
  }
  throw std::logic_error("bad type");
}

}  // namespace

CloudBuilder::CloudBuilder(std::vector<FieldSpec> fields, std::uint32_t point_step, bool big_endian)
    : fields_(std::move(fields)), point_step_(point_step), big_endian_(big_endian) {}

CloudBuilder& CloudBuilder::Point(const std::vector<double>& values) {
  if (values.size() != fields_.size()) throw std::logic_error("one value per field");
  std::vector<std::uint8_t> point(point_step_, 0xAB);  // padding bytes are garbage, not zeros
  for (std::size_t k = 0; k < fields_.size(); ++k) {
    std::uint8_t* at = point.data() + fields_[k].offset;
    const std::size_t size = WriteAs(fields_[k].type, at, values[k]);
    if (big_endian_) std::reverse(at, at + size);
  }
  points_.push_back(std::move(point));
  return *this;
}

msgs::PointCloud2 CloudBuilder::Build(std::int64_t header_stamp_ns, std::uint32_t height,
                                      std::uint32_t row_padding) const {
  msgs::PointCloud2 cloud;
  cloud.header.stamp_ns = header_stamp_ns;
  cloud.header.frame_id = "lidar";
  for (const FieldSpec& f : fields_)
    cloud.fields.push_back({f.name, f.offset, static_cast<std::uint8_t>(f.type), 1});
  cloud.is_bigendian = big_endian_;
  cloud.point_step = point_step_;
  cloud.height = height;
  cloud.width = static_cast<std::uint32_t>(points_.size() / height);
  cloud.row_step = cloud.width * point_step_ + row_padding;
  for (std::uint32_t row = 0; row < height; ++row) {
    for (std::uint32_t col = 0; col < cloud.width; ++col) {
      const auto& p = points_[row * cloud.width + col];
      cloud.data.insert(cloud.data.end(), p.begin(), p.end());
    }
    cloud.data.insert(cloud.data.end(), row_padding, 0xCD);
  }
  return cloud;
}

}  // namespace pgff::loaders::test

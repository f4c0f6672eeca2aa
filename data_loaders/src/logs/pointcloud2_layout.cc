#include "logs/pointcloud2_layout.h"

#include <fmt/format.h>

#include <algorithm>

#include "common/binary_io.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

using msgs::PointFieldType;

ScalarKind KindOf(PointFieldType type) {
  switch (type) {
    case PointFieldType::kInt8:
    case PointFieldType::kInt16:
    case PointFieldType::kInt32:
      return ScalarKind::kSigned;
    case PointFieldType::kUint8:
    case PointFieldType::kUint16:
    case PointFieldType::kUint32:
      return ScalarKind::kUnsigned;
    case PointFieldType::kFloat32:
    case PointFieldType::kFloat64:
      return ScalarKind::kFloat;
  }
  return ScalarKind::kFloat;
}

void CheckField(const msgs::PointField& field, std::uint32_t point_step, const std::string& what) {
  const std::size_t size = PointFieldSize(field.datatype);
  if (size == 0) {
    throw InputError(fmt::format("{}: PointCloud2 field '{}': datatype {}, expected 1..8 (int8..float64)",
                                 what, field.name, field.datatype));
  }
  if (field.count == 0) {
    throw InputError(fmt::format("{}: PointCloud2 field '{}': count 0, expected >= 1", what, field.name));
  }
  const std::uint64_t end = std::uint64_t{field.offset} + std::uint64_t{size} * field.count;
  if (end > point_step) {
    throw InputError(fmt::format(
        "{}: PointCloud2 field '{}': offset {} + {} x {} bytes ends at byte {}, "
        "expected within point_step {}",
        what, field.name, field.offset, field.count, PointFieldTypeName(field.datatype), end, point_step));
  }
}

}  // namespace

std::size_t PointFieldSize(std::uint8_t datatype) {
  switch (static_cast<PointFieldType>(datatype)) {
    case PointFieldType::kInt8:
    case PointFieldType::kUint8:
      return 1;
    case PointFieldType::kInt16:
    case PointFieldType::kUint16:
      return 2;
    case PointFieldType::kInt32:
    case PointFieldType::kUint32:
    case PointFieldType::kFloat32:
      return 4;
    case PointFieldType::kFloat64:
      return 8;
  }
  return 0;
}

std::string PointFieldTypeName(std::uint8_t datatype) {
  constexpr const char* kNames[] = {"int8",  "uint8",  "int16",   "uint16",
                                    "int32", "uint32", "float32", "float64"};
  if (datatype >= 1 && datatype <= 8) return kNames[datatype - 1];
  return fmt::format("datatype {}", datatype);
}

bool IsFloatType(PointFieldType type) {
  return type == PointFieldType::kFloat32 || type == PointFieldType::kFloat64;
}

void CheckPointCloud2Layout(const msgs::PointCloud2& cloud, const std::string& what) {
  for (const msgs::PointField& field : cloud.fields) CheckField(field, cloud.point_step, what);
  // Without this, width x height (up to 2^64) would be unbounded by the data size.
  if (cloud.point_step == 0 && std::uint64_t{cloud.width} * cloud.height > 0) {
    throw InputError(fmt::format("{}: PointCloud2 point_step 0 for {} x {} points, expected > 0", what,
                                 cloud.width, cloud.height));
  }
  const std::uint64_t row_bytes = std::uint64_t{cloud.point_step} * cloud.width;
  if (row_bytes > cloud.row_step) {
    throw InputError(
        fmt::format("{}: PointCloud2 point_step {} x width {} = {} bytes, expected <= row_step {}", what,
                    cloud.point_step, cloud.width, row_bytes, cloud.row_step));
  }
  const std::uint64_t data_bytes = std::uint64_t{cloud.row_step} * cloud.height;
  if (data_bytes > cloud.data.size()) {
    throw InputError(
        fmt::format("{}: PointCloud2 row_step {} x height {} = {} bytes, but data holds {} "
                    "(truncated message)",
                    what, cloud.row_step, cloud.height, data_bytes, cloud.data.size()));
  }
}

std::optional<FieldAccess> FindField(const msgs::PointCloud2& cloud, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    const auto it = std::find_if(cloud.fields.begin(), cloud.fields.end(),
                                 [&](const msgs::PointField& f) { return f.name == name; });
    if (it == cloud.fields.end()) continue;
    return FieldAccess{it->name, it->offset, static_cast<PointFieldType>(it->datatype),
                       PointFieldSize(it->datatype)};
  }
  return std::nullopt;
}

double ReadFieldValue(const std::uint8_t* point, const FieldAccess& field, bool big_endian) {
  return LoadScalar(reinterpret_cast<const char*>(point) + field.offset, KindOf(field.type), field.size,
                    big_endian);
}

}  // namespace pgff::loaders

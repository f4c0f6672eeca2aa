// One PLY or PCD file through Open3D's tensor reader (custom attributes kept), kept out of the other
// translation units so that Open3D's headers are compiled once.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pgff/common/scan.h"

namespace pgff::loaders {

struct CloudFile {
  Scan scan;                  ///< positions, intensity and ring when present; no time yet
  std::vector<double> times;  ///< raw per-point time values (unit unknown), empty without a time field
  std::string time_field;     ///< the attribute they came from
};

/// Reads `path` (.ply or .pcd, NaN points kept); throws InputError naming the file when Open3D cannot
/// read it or it has no x y z.
CloudFile ReadCloudFile(const std::filesystem::path& path);

}  // namespace pgff::loaders

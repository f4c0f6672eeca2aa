// One PLY or PCD scan file (pgff's own readers: results/ply.h and pcd_file.h) as a scan with its raw
// per-point times.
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

/// Reads `path` (.ply or .pcd by its extension, NaN points kept; intensity, ring and time from the first of
/// their usual names). Throws InputError naming the file (and the line or point) when it is not a file of
/// that format, has no x y z, or a ring value is not a whole number 0..65535.
CloudFile ReadCloudFile(const std::filesystem::path& path);

}  // namespace pgff::loaders

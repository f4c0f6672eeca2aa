// PCD files: pgff's one reader of the format (the point-cloud folder's .pcd scans).
//
// As the specification (pointclouds.org, "The PCD (Point Cloud Data) file format", v0.7) writes it and PCL's
// PCDReader reads it: a header of VERSION FIELDS SIZE TYPE COUNT WIDTH HEIGHT VIEWPOINT POINTS DATA (each
// once, in that order; comments start with '#'; COUNT, HEIGHT, VIEWPOINT and POINTS may be left out), then
// the points as ascii lines, packed little-endian binary rows, or binary_compressed (LZF, one field after
// the other). Every count is checked against the file's size before anything is allocated from it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pgff::loaders {

struct PcdColumns {
  std::size_t points = 0;
  std::vector<std::string> names;           ///< the fields of COUNT 1, in file order (x, y, z among them)
  std::vector<std::vector<double>> values;  ///< values[k][i]: field names[k] of point i
  std::vector<std::string> skipped;         ///< fields of COUNT > 1 (descriptors, padding): not kept
};

/// Throws InputError naming the file and the header line or point that is not as the format says: an
/// unknown or repeated key, lists that do not match FIELDS, a SIZE that is not 1/2/4/8 (4/8 for TYPE F),
/// POINTS unequal to WIDTH x HEIGHT, no x y z, more points than the file's bytes can hold, a value that is
/// not a number, LZF data that does not decompress to exactly the points' bytes.
PcdColumns ReadPcd(const std::filesystem::path& path);

}  // namespace pgff::loaders

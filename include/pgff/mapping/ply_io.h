// Binary little-endian PLY for point clouds with named per-point attributes (map.ply, DESIGN.md 5). Our
// own writer: one "vertex" element with float x y z followed by one float property per attribute, in the
// cloud's order (the global map gives intensity, time, weight, surprise, consensus). Open3D's tensor reader
// and CloudCompare read the attributes as scalar fields.
#pragma once

#include <string>

#include "pgff/mapping/attributed_cloud.h"

namespace pgff {

/// Writes the cloud (checked consistent; attribute names must be PLY words, checked). Throws RuntimeError
/// naming the path when it cannot be written.
void WritePly(const std::string& path, const AttributedCloud& cloud);

/// Reads the "vertex" element of a binary little-endian PLY: x y z (float or double) into points, every
/// other scalar property (char/uchar/short/ushort/int/uint/float/double, also int8..float64 spellings)
/// into a float attribute of the same name. Fixed-size elements before "vertex" are skipped, elements
/// after it ignored. Throws InputError naming the file and what was expected: not a PLY, another format
/// (ascii, big endian), no vertex element or x/y/z, list properties in or before it, truncated data.
AttributedCloud ReadPly(const std::string& path);

}  // namespace pgff

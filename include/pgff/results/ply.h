// The one PLY codec of the project: map.ply and the weight snapshots of a results folder (DESIGN.md 5),
// read back by the figures, the benchmarks and the tests.
//
// Writer: binary little-endian, one "vertex" element with float x y z followed by one float property per
// attribute, in the cloud's order (the global map gives intensity, time, weight, surprise, consensus).
// Open3D's tensor reader and CloudCompare read the attributes as scalar fields.
//
// Reader: binary_little_endian, binary_big_endian and ascii. x y z (any scalar type) into points, every
// other scalar property of "vertex" (char/uchar/short/ushort/int/uint/float/double, also the int8..float64
// spellings) into a float attribute of the same name, in file order. Elements before "vertex" are skipped
// (in a binary file they must have fixed-size rows), elements after it are ignored. The same reader gives
// the vertex properties as double columns (ReadPlyColumns) to the point-cloud folder loader, whose
// per-point absolute stamps need more than a float's 24 bits.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pgff/mapping/attributed_cloud.h"

namespace pgff::results {

/// Writes the cloud atomically (atomic_file.h). The cloud must be consistent and its attribute names PLY
/// words other than x, y, z (checked: a bug otherwise). Throws RuntimeError naming the path when it cannot
/// be written.
void WritePly(const std::filesystem::path& path, const AttributedCloud& cloud);

/// Throws InputError naming the file and what was expected: not a PLY, an unknown format, no
/// vertex element or x/y/z, a list property in the vertex element (or in a binary element before it),
/// truncated data (checked against the file size before anything is allocated), a non-number in ascii.
AttributedCloud ReadPly(const std::filesystem::path& path);

/// The vertex element's properties, x y z included, in file order, each as one double per vertex.
struct PlyColumns {
  std::size_t rows = 0;
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  ///< values[k][i]: property names[k] of vertex i
};

/// The same checks and errors as ReadPly (x, y and z must be there).
PlyColumns ReadPlyColumns(const std::filesystem::path& path);

}  // namespace pgff::results

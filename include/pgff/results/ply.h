// The one PLY codec of the project: map.ply and the weight snapshots of a results folder (DESIGN.md 5),
// read back by the figures, the benchmarks and the tests.
//
// Writer: binary little-endian, one "vertex" element with float x y z followed by one float property per
// attribute, in the cloud's order (the global map gives intensity, time, weight, surprise, consensus).
// Open3D's tensor reader and CloudCompare read the attributes as scalar fields.
//
// Reader: binary_little_endian and ascii. x y z (any scalar type) into points, every other scalar property
// of "vertex" (char/uchar/short/ushort/int/uint/float/double, also the int8..float64 spellings) into a float
// attribute of the same name, in file order. Elements before "vertex" are skipped (in a binary file they
// must have fixed-size rows), elements after it are ignored.
#pragma once

#include <filesystem>

#include "pgff/mapping/attributed_cloud.h"

namespace pgff::results {

/// Writes the cloud atomically (atomic_file.h). The cloud must be consistent and its attribute names PLY
/// words other than x, y, z (checked: a bug otherwise). Throws RuntimeError naming the path when it cannot
/// be written.
void WritePly(const std::filesystem::path& path, const AttributedCloud& cloud);

/// Throws InputError naming the file and what was expected: not a PLY, another format (big endian), no
/// vertex element or x/y/z, a list property in the vertex element (or in a binary element before it),
/// truncated data (checked against the file size before anything is allocated), a non-number in ascii.
AttributedCloud ReadPly(const std::filesystem::path& path);

}  // namespace pgff::results

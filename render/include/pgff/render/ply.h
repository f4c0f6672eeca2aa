// A small PLY reader/writer for point clouds with named per-point float attributes (map.ply and the
// weight snapshots of a results folder), so that render does not depend on the mapping module.
// Reads binary_little_endian and ascii files whose first element is `vertex` with scalar properties
// (any PLY scalar type, converted to float); x, y, z are required. Other elements after the vertices
// are ignored.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pgff::render {

struct PlyCloud {
  std::vector<Eigen::Vector3f> positions;
  /// (name, one value per point) for every vertex property other than x, y, z, in file order.
  std::vector<std::pair<std::string, std::vector<float>>> attributes;

  std::size_t Size() const { return positions.size(); }
  /// nullptr when the cloud has no attribute of that name.
  const std::vector<float>* Attribute(const std::string& name) const;
};

/// Throws pgff::InputError naming the file and what is wrong (format, missing x/y/z, truncated data).
PlyCloud ReadPly(const std::filesystem::path& path);

/// Binary little-endian, float x y z then one float property per attribute. Throws pgff::RuntimeError.
void WritePly(const std::filesystem::path& path, const PlyCloud& cloud);

}  // namespace pgff::render

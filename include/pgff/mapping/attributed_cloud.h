// A point cloud with named float attributes, index-aligned with the points (DESIGN.md 1.3): what the
// global map produces and map.ply holds.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace pgff {

struct PointAttribute {
  std::string name;           ///< PLY property name (intensity, time, weight, surprise, consensus, ...)
  std::vector<float> values;  ///< one per point; NaN = not known for that point
};

struct AttributedCloud {
  std::vector<Eigen::Vector3f> points;  ///< world frame, m
  std::vector<PointAttribute> attributes;

  std::size_t Size() const { return points.size(); }
  /// The attribute's values, or nullptr when the cloud has none of that name.
  const std::vector<float>* Find(std::string_view name) const;
  /// Empty string when every attribute has one value per point and the names are distinct; else what is
  /// wrong.
  std::string CheckConsistent() const;
};

}  // namespace pgff

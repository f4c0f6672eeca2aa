#include "pgff/sim/world.h"

#include <Eigen/Geometry>
#include <cmath>

#include "pgff/common/error.h"

namespace pgff::sim {

void TriangleMesh::Append(const TriangleMesh& other) {
  PGFF_CHECK(other.triangle_material.size() == other.triangles.size(), "one material per triangle");
  const Eigen::Vector3i offset = Eigen::Vector3i::Constant(static_cast<int>(vertices.size()));
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const Eigen::Vector3i& t : other.triangles) triangles.push_back(t + offset);
  triangle_material.insert(triangle_material.end(), other.triangle_material.begin(),
                           other.triangle_material.end());
}

namespace {

Eigen::Matrix4d PoseOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double fraction) {
  const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.topRightCorner<3, 1>() = a + fraction * (b - a);
  return T;
}

}  // namespace

Eigen::Matrix4d DynamicObject::T_world_object(double t_s) const {
  PGFF_CHECK(path_world.size() >= 2, "a dynamic object needs a path of at least two points");
  const std::size_t n = path_world.size();
  double length_m = 0.0;
  for (std::size_t i = 0; i < n; ++i) length_m += (path_world[(i + 1) % n] - path_world[i]).norm();
  PGFF_CHECK(length_m > 0.0, "dynamic object path has zero length");
  double s = std::fmod(phase_m + speed_mps * t_s, length_m);
  if (s < 0.0) s += length_m;
  // The path is closed: the last point connects back to the first.
  std::size_t last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = path_world[i];
    const Eigen::Vector3d& b = path_world[(i + 1) % n];
    const double seg = (b - a).norm();
    if (seg <= 0.0) continue;
    if (s <= seg) return PoseOnSegment(a, b, s / seg);
    s -= seg;
    last = i;
  }
  // Only rounding leaves s past the end: the object is at the end of the last segment.
  return PoseOnSegment(path_world[last], path_world[(last + 1) % n], 1.0);
}

}  // namespace pgff::sim

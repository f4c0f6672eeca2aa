#include "pgff/viewer/display_cloud.h"

#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "pgff/common/error.h"

namespace pgff::viewer {

namespace {

// 21 bits per axis (about 2 M voxels along each side) is far more than a display subsample needs.
std::uint64_t VoxelKey(const Eigen::Vector3f& p, double inv_voxel_m) {
  auto cell = [&](float v) {
    const auto i = static_cast<std::int64_t>(std::floor(static_cast<double>(v) * inv_voxel_m));
    return static_cast<std::uint64_t>(i + (std::int64_t{1} << 20)) & 0x1FFFFFu;
  };
  return (cell(p.x()) << 42) | (cell(p.y()) << 21) | cell(p.z());
}

}  // namespace

std::vector<std::size_t> VoxelSubsampleIndices(const AttributedCloud& cloud, double voxel_m) {
  if (!(voxel_m > 0)) throw InputError("voxel subsample: the voxel edge must be > 0 m");
  std::unordered_set<std::uint64_t> occupied;
  occupied.reserve(cloud.Size() / 4 + 16);
  std::vector<std::size_t> kept;
  const double inv = 1.0 / voxel_m;
  for (std::size_t i = 0; i < cloud.Size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    if (occupied.insert(VoxelKey(cloud.points[i], inv)).second) kept.push_back(i);
  }
  return kept;
}

AttributedCloud SelectPoints(const AttributedCloud& cloud, const std::vector<std::size_t>& indices) {
  AttributedCloud out;
  out.points.reserve(indices.size());
  for (std::size_t i : indices) out.points.push_back(cloud.points[i]);
  for (const PointAttribute& a : cloud.attributes) {
    PointAttribute selected{a.name, {}};
    selected.values.reserve(indices.size());
    for (std::size_t i : indices) selected.values.push_back(a.values[i]);
    out.attributes.push_back(std::move(selected));
  }
  return out;
}

BudgetSubsample SubsampleToBudget(const AttributedCloud& cloud, std::size_t budget) {
  if (cloud.Size() <= budget || budget == 0) return {cloud, 0.0};
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
  for (const Eigen::Vector3f& p : cloud.points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d extent = (hi - lo).cast<double>().cwiseMax(1e-3);
  // Start where a filled box would just fit, which is too fine for a surface; each pass then grows the
  // edge by the square root of the overshoot (surface scaling) plus 5 %. That can overshoot the other way
  // (a thin, evenly filled ground), so a few bisection steps between the last edge that was too fine and
  // the first that fits bring the count back to at least 80 % of the budget.
  double voxel_m = std::cbrt(extent.prod() / static_cast<double>(budget));
  double too_fine_m = 0;
  std::vector<std::size_t> kept = VoxelSubsampleIndices(cloud, voxel_m);
  for (int pass = 0; kept.size() > budget && pass < 30; ++pass) {
    too_fine_m = voxel_m;
    voxel_m *= std::sqrt(static_cast<double>(kept.size()) / static_cast<double>(budget)) * 1.05;
    kept = VoxelSubsampleIndices(cloud, voxel_m);
  }
  // The start can also be too coarse (a flat, thin cloud): shrink until an edge is over the budget.
  for (int pass = 0; too_fine_m == 0 && kept.size() < budget * 4 / 5 && pass < 10; ++pass) {
    const double smaller_m = 0.7 * voxel_m;
    std::vector<std::size_t> smaller = VoxelSubsampleIndices(cloud, smaller_m);
    if (smaller.size() > budget) {
      too_fine_m = smaller_m;
    } else {
      voxel_m = smaller_m;
      kept = std::move(smaller);
    }
  }
  for (int step = 0; step < 5 && too_fine_m > 0 && kept.size() < budget * 4 / 5; ++step) {
    const double mid_m = std::sqrt(too_fine_m * voxel_m);
    std::vector<std::size_t> mid = VoxelSubsampleIndices(cloud, mid_m);
    if (mid.size() > budget) {
      too_fine_m = mid_m;
    } else {
      voxel_m = mid_m;
      kept = std::move(mid);
    }
  }
  return {SelectPoints(cloud, kept), voxel_m};
}

}  // namespace pgff::viewer

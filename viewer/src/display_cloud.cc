#include "pgff/viewer/display_cloud.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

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

// A set of voxel keys with open addressing (linear probing, at most half full): about three times faster
// than std::unordered_set on 10 M points, which is most of the time a 10 M-point map takes to open.
class VoxelSet {
 public:
  explicit VoxelSet(std::size_t expected) { Resize(std::max<std::size_t>(1024, 2 * expected)); }

  bool Insert(std::uint64_t key) {
    for (std::size_t i = Slot(key);; i = (i + 1) & mask_) {
      if (slots_[i] == key) return false;
      if (slots_[i] != kEmpty) continue;
      slots_[i] = key;
      if (2 * ++size_ > slots_.size()) Resize(2 * slots_.size());
      return true;
    }
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // VoxelKey never sets the top bit

  // Fibonacci hashing: the top bits of the product depend on every bit of the key.
  std::size_t Slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void Resize(std::size_t at_least) {
    std::size_t n = 2;
    shift_ = 63;
    while (n < at_least) n <<= 1, --shift_;
    std::vector<std::uint64_t> old = std::move(slots_);
    slots_.assign(n, kEmpty);
    mask_ = n - 1;
    size_ = 0;
    for (std::uint64_t key : old)
      if (key != kEmpty) Insert(key);
  }

  std::vector<std::uint64_t> slots_;
  std::size_t mask_ = 0, size_ = 0;
  int shift_ = 63;  ///< 64 - log2(slots)
};

struct Kept {
  std::vector<std::size_t> indices;
  std::size_t scanned = 0;  ///< points looked at before stopping
  /// The count over the whole cloud, extrapolated from the share scanned when the scan stopped early.
  double EstimatedCount(std::size_t cloud_size) const {
    return scanned == 0 ? 0.0 : static_cast<double>(indices.size()) * cloud_size / scanned;
  }
};

// The first point of each voxel, in index order; stops once more than `stop_after` are kept (the caller
// then only needs to know the edge is too fine, and by about how much).
Kept FirstPerVoxel(const AttributedCloud& cloud, double voxel_m, std::size_t stop_after) {
  if (!(voxel_m > 0)) throw InputError("voxel subsample: the voxel edge must be > 0 m");
  VoxelSet occupied(std::min(cloud.Size(), stop_after) / 2);
  Kept kept;
  const double inv = 1.0 / voxel_m;
  for (; kept.scanned < cloud.Size() && kept.indices.size() <= stop_after; ++kept.scanned) {
    const Eigen::Vector3f& p = cloud.points[kept.scanned];
    if (p.allFinite() && occupied.Insert(VoxelKey(p, inv))) kept.indices.push_back(kept.scanned);
  }
  return kept;
}

}  // namespace

std::vector<std::size_t> VoxelSubsampleIndices(const AttributedCloud& cloud, double voxel_m) {
  return FirstPerVoxel(cloud, voxel_m, cloud.Size()).indices;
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

namespace {

Eigen::Vector3d FiniteExtent(const AttributedCloud& cloud) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
  for (const Eigen::Vector3f& p : cloud.points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).cast<double>().cwiseMax(1e-3);
}

}  // namespace

BudgetSubsample SubsampleToBudget(const AttributedCloud& cloud, std::size_t budget) {
  if (cloud.Size() <= budget || budget == 0) return {cloud, 0.0};
  const Eigen::Vector3d extent = FiniteExtent(cloud);
  // Start where a filled box would just fit, which is too fine for a surface; each pass then grows the
  // edge by the square root of the overshoot (surface scaling) plus 5 %. That can overshoot the other way
  // (a thin, evenly filled ground), so a few bisection steps between the last edge that was too fine and
  // the first that fits bring the count back to at least 80 % of the budget.
  double voxel_m = std::cbrt(extent.prod() / static_cast<double>(budget));
  double too_fine_m = 0;
  Kept kept = FirstPerVoxel(cloud, voxel_m, budget);
  for (int pass = 0; kept.indices.size() > budget && pass < 30; ++pass) {
    too_fine_m = voxel_m;
    voxel_m *=
        std::max(1.2, std::sqrt(kept.EstimatedCount(cloud.Size()) / static_cast<double>(budget)) * 1.05);
    kept = FirstPerVoxel(cloud, voxel_m, budget);
  }
  // The start can also be too coarse (a flat, thin cloud): shrink until an edge is over the budget.
  for (int pass = 0; too_fine_m == 0 && kept.indices.size() < budget * 4 / 5 && pass < 10; ++pass) {
    const double smaller_m = 0.7 * voxel_m;
    Kept smaller = FirstPerVoxel(cloud, smaller_m, budget);
    if (smaller.indices.size() > budget) {
      too_fine_m = smaller_m;
    } else {
      voxel_m = smaller_m;
      kept = std::move(smaller);
    }
  }
  for (int step = 0; step < 5 && too_fine_m > 0 && kept.indices.size() < budget * 4 / 5; ++step) {
    const double mid_m = std::sqrt(too_fine_m * voxel_m);
    Kept mid = FirstPerVoxel(cloud, mid_m, budget);
    if (mid.indices.size() > budget) {
      too_fine_m = mid_m;
    } else {
      voxel_m = mid_m;
      kept = std::move(mid);
    }
  }
  return {SelectPoints(cloud, kept.indices), voxel_m};
}

}  // namespace pgff::viewer

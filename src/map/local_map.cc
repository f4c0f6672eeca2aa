// LocalMap storage: insertion with the density bound, removal of far voxels, per-voxel statistics.
#include "pgff/map/local_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>

#include "pgff/common/error.h"

namespace pgff {

namespace {

// Below this many touched voxels the plane refresh runs inline (TBB overhead would dominate).
constexpr std::size_t kParallelPlaneUpdateMin = 512;

// Generations of every map in the process (LocalMap::Generation): distinct across maps and copies.
std::atomic<std::uint64_t> next_generation{1};

// Sign convention for eigenvector normals, so a plane does not flip with the eigen solver's whim.
Eigen::Vector3d CanonicalSign(const Eigen::Vector3d& n) {
  Eigen::Index i = 0;
  n.cwiseAbs().maxCoeff(&i);
  return n[i] < 0.0 ? Eigen::Vector3d(-n) : n;
}

}  // namespace

LocalMap::LocalMap(const LocalMapParams& params) : params_(params) {
  const ValidationErrors errors = params_.Validate();
  PGFF_CHECK(errors.empty(), "invalid LocalMapParams: {}", fmt::join(errors, "; "));
  inv_voxel_size_ = 1.0 / params_.voxel_size_m;
  block_floats_ = 3 * static_cast<std::size_t>(params_.max_points_per_voxel);
  RecordChange({});
}

void LocalMap::RecordChange(std::vector<Eigen::Vector3i> removed_blocks) {
  history_.push_back(Change{next_generation.fetch_add(1), std::move(removed_blocks)});
  if (history_.size() > kHistoryLength) history_.pop_front();
}

bool LocalMap::RemovedBlocksSince(std::uint64_t generation, std::vector<Eigen::Vector3i>& out) const {
  auto it = std::find_if(history_.begin(), history_.end(),
                         [&](const Change& c) { return c.generation == generation; });
  if (it == history_.end()) return false;
  for (++it; it != history_.end(); ++it)
    out.insert(out.end(), it->removed_blocks.begin(), it->removed_blocks.end());
  return true;
}

void LocalMap::Clear() {
  index_.Clear();
  counts_.clear();
  voxel_of_slot_.clear();
  voxels_.clear();
  offsets_.clear();
  free_slots_.clear();
  num_points_ = 0;
  block_points_.clear();
  history_.clear();  // generations from before are no longer in the history
  RecordChange({});
}

Eigen::Vector3i LocalMap::VoxelIndexOf(const Eigen::Vector3d& p_world) const {
  // Clamped before the cast so a far (e.g. diverged) point gives an out-of-range index, not UB.
  const auto axis = [this](double x) {
    return static_cast<int>(std::clamp(std::floor(x * inv_voxel_size_), -2.0e9, 2.0e9));
  };
  return {axis(p_world.x()), axis(p_world.y()), axis(p_world.z())};
}

std::uint32_t LocalMap::FindSlot(const Eigen::Vector3i& voxel) const {
  if (!VoxelBlockIndex::InRange(voxel)) return VoxelBlockIndex::kNotFound;
  return index_.Find(voxel);
}

std::uint32_t LocalMap::NewSlot(const Eigen::Vector3i& voxel) {
  std::uint32_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    PGFF_CHECK(voxels_.size() < VoxelBlockIndex::kNotFound, "local map slot count overflow");
    slot = static_cast<std::uint32_t>(voxels_.size());
    voxels_.emplace_back();
    counts_.push_back(0);
    voxel_of_slot_.emplace_back();
    offsets_.resize(offsets_.size() + block_floats_);
  }
  voxels_[slot] = Voxel{};
  voxel_of_slot_[slot] = voxel;
  index_.Insert(voxel, slot);
  return slot;
}

Eigen::Vector3d LocalMap::PointOf(std::uint32_t slot, std::uint32_t point) const {
  const float* p = Offsets(slot) + 3 * std::size_t{point};
  return VoxelCentre(voxel_of_slot_[slot]) + Eigen::Vector3d(p[0], p[1], p[2]);
}

Eigen::Vector3f LocalMap::StoredOffset(const Eigen::Vector3d& p_world, const Eigen::Vector3i& voxel) const {
  const Eigen::Vector3d centre = VoxelCentre(voxel);
  Eigen::Vector3f offset = (p_world - centre).cast<float>();
  // Rounding to float may land a point just below the upper face on it; pull it back inside, so every
  // stored point lies in its own voxel (VoxelIndexOf(Points()[i]) is the voxel holding it).
  for (int a = 0; a < 3; ++a) {
    while (VoxelIndexOf(centre + offset.cast<double>())[a] != voxel[a])
      offset[a] = std::nextafter(offset[a], 0.0f);
  }
  return offset;
}

bool LocalMap::TryInsertPoint(const Eigen::Vector3d& p_world, std::vector<std::uint32_t>& touched) {
  if (!p_world.allFinite()) return false;
  const Eigen::Vector3i voxel_index = VoxelIndexOf(p_world);
  if (!VoxelBlockIndex::InRange(voxel_index)) return false;
  std::uint32_t slot = index_.Find(voxel_index);
  if (slot == VoxelBlockIndex::kNotFound) slot = NewSlot(voxel_index);

  const int count = counts_[slot];
  if (count >= params_.max_points_per_voxel) return false;
  const Eigen::Vector3f offset = StoredOffset(p_world, voxel_index);
  float* block = Offsets(slot);
  const float min_spacing2 = static_cast<float>(params_.min_point_spacing_m * params_.min_point_spacing_m);
  for (int j = 0; j < count; ++j) {
    const float* q = block + 3 * j;
    const float dx = q[0] - offset.x(), dy = q[1] - offset.y(), dz = q[2] - offset.z();
    if (dx * dx + dy * dy + dz * dz < min_spacing2) return false;
  }
  float* stored_at = block + 3 * count;
  stored_at[0] = offset.x();
  stored_at[1] = offset.y();
  stored_at[2] = offset.z();
  counts_[slot] = static_cast<std::uint16_t>(count + 1);
  // A block number is fresh (resized in) or was freed with its count back at 0 (RemoveFar).
  const std::uint32_t b = index_.BlockNumber(VoxelBlockIndex::BlockOf(voxel_index));
  if (block_points_.size() < index_.BlockCapacity()) block_points_.resize(index_.BlockCapacity(), 0);
  ++block_points_[b];
  Voxel& voxel = voxels_[slot];
  // Statistics of the stored (float) offsets, so they equal a recomputation from Points().
  const Eigen::Vector3d stored = offset.cast<double>();
  voxel.sum += stored;
  voxel.sum_outer += stored * stored.transpose();
  if (!voxel.plane_dirty) {
    voxel.plane_dirty = true;
    touched.push_back(slot);
  }
  return true;
}

std::size_t LocalMap::Insert(const std::vector<Eigen::Vector3d>& points_world) {
  std::vector<std::uint32_t> touched;
  std::size_t inserted = 0;
  for (const Eigen::Vector3d& p : points_world) inserted += TryInsertPoint(p, touched) ? 1 : 0;
  num_points_ += inserted;
  if (inserted > 0) RecordChange({});

  // Each touched voxel's plane is refreshed once per call; voxels are independent, so the parallel loop
  // gives the same result for any thread count.
  const auto update = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) UpdatePlane(touched[i]);
  };
  if (touched.size() < kParallelPlaneUpdateMin) {
    update(0, touched.size());
  } else {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, touched.size(), 128),
                      [&](const tbb::blocked_range<std::size_t>& r) { update(r.begin(), r.end()); });
  }
  return inserted;
}

void LocalMap::UpdatePlane(std::uint32_t slot) {
  Voxel& voxel = voxels_[slot];
  voxel.plane_dirty = false;
  VoxelPlane& plane = voxel.plane;
  const int count = counts_[slot];
  const double n = count;
  const Eigen::Vector3d mean_offset = voxel.sum / n;
  plane.num_points = count;
  plane.mean_world = VoxelCentre(voxel_of_slot_[slot]) + mean_offset;
  if (count < 3) return;
  const Eigen::Matrix3d covariance = voxel.sum_outer / n - mean_offset * mean_offset.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  const Eigen::Vector3d& l = solver.eigenvalues();  // ascending: l3, l2, l1
  const double l3 = std::max(l[0], 0.0);
  plane.planarity = l[2] > 0.0 ? std::clamp((l[1] - l3) / l[2], 0.0, 1.0) : 0.0;
  plane.thickness_m = std::sqrt(l3);
  plane.normal_world = CanonicalSign(solver.eigenvectors().col(0).normalized());
}

std::size_t LocalMap::RemoveFar(const Eigen::Vector3d& sensor_world) {
  const double extent2 = params_.extent_m * params_.extent_m;
  std::size_t removed = 0;
  std::vector<Eigen::Vector3i> removed_blocks;
  for (std::size_t slot = 0; slot < voxels_.size(); ++slot) {
    if (counts_[slot] == 0) continue;
    const Eigen::Vector3i& voxel = voxel_of_slot_[slot];
    if ((VoxelCentre(voxel) - sensor_world).squaredNorm() <= extent2) continue;
    const Eigen::Vector3i block = VoxelBlockIndex::BlockOf(voxel);
    block_points_[index_.BlockNumber(block)] -= counts_[slot];
    removed_blocks.push_back(block);
    const bool erased = index_.Erase(voxel);
    PGFF_CHECK(erased, "voxel ({}, {}, {}) missing from the hash", voxel.x(), voxel.y(), voxel.z());
    removed += counts_[slot];
    counts_[slot] = 0;
    free_slots_.push_back(static_cast<std::uint32_t>(slot));
  }
  num_points_ -= removed;
  if (removed > 0) {
    const auto key_less = [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
      return VoxelHashIndex::Key(a) < VoxelHashIndex::Key(b);
    };
    std::sort(removed_blocks.begin(), removed_blocks.end(), key_less);
    removed_blocks.erase(std::unique(removed_blocks.begin(), removed_blocks.end()), removed_blocks.end());
    RecordChange(std::move(removed_blocks));
  }
  return removed;
}

std::optional<VoxelPlane> LocalMap::PlaneAt(const Eigen::Vector3d& p_world) const {
  if (!p_world.allFinite()) return std::nullopt;
  const std::uint32_t slot = FindSlot(VoxelIndexOf(p_world));
  if (slot == VoxelBlockIndex::kNotFound || counts_[slot] < 3) return std::nullopt;
  return voxels_[slot].plane;
}

std::optional<VoxelStatistics> LocalMap::StatisticsAt(const Eigen::Vector3d& p_world) const {
  if (!p_world.allFinite()) return std::nullopt;
  const std::uint32_t slot = FindSlot(VoxelIndexOf(p_world));
  if (slot == VoxelBlockIndex::kNotFound) return std::nullopt;
  const Voxel& voxel = voxels_[slot];
  const double n = counts_[slot];
  const Eigen::Vector3d mean_offset = voxel.sum / n;
  VoxelStatistics s;
  s.num_points = counts_[slot];
  s.mean_world = VoxelCentre(voxel_of_slot_[slot]) + mean_offset;
  s.covariance = voxel.sum_outer / n - mean_offset * mean_offset.transpose();
  return s;
}

std::vector<Eigen::Vector3d> LocalMap::Points() const {
  std::vector<Eigen::Vector3d> points;
  points.reserve(num_points_);
  for (std::size_t slot = 0; slot < voxels_.size(); ++slot) {
    for (int j = 0; j < counts_[slot]; ++j) {
      points.push_back(PointOf(static_cast<std::uint32_t>(slot), static_cast<std::uint32_t>(j)));
    }
  }
  return points;
}

}  // namespace pgff

#include "pgff/mapping/voxel_accumulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"

namespace pgff {
namespace {

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

using Index3 = Eigen::Matrix<std::int64_t, 3, 1>;

/// Running weighted mean: merging n_add samples of mean m_add into n_old samples of mean m_old. Means, not
/// sums, so that float stays accurate however many points a voxel collects.
inline float MergeMean(float m_old, std::uint32_t n_old, float m_add, std::uint32_t n_add) {
  const double n = static_cast<double>(n_old) + static_cast<double>(n_add);
  return static_cast<float>(m_old + (static_cast<double>(m_add) - m_old) * (static_cast<double>(n_add) / n));
}

}  // namespace

std::uint64_t VoxelSlotTable::Mix(VoxelKey key) {
  std::uint64_t z = key + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

void VoxelSlotTable::Reserve(std::size_t n) {
  while (cells_.size() < 2 * n) Grow();
}

void VoxelSlotTable::Grow() {
  std::vector<Cell> old = std::move(cells_);
  cells_.assign(old.empty() ? 1024 : 2 * old.size(), Cell{});
  size_ = 0;
  bool inserted = false;
  for (const Cell& c : old) {
    if (c.slot != kEmpty) FindOrInsert(c.key, c.slot, inserted);
  }
}

std::uint32_t VoxelSlotTable::FindOrInsert(VoxelKey key, std::uint32_t next_slot, bool& inserted) {
  if (2 * (size_ + 1) > cells_.size()) Grow();
  const std::size_t mask = cells_.size() - 1;
  for (std::size_t c = Mix(key) & mask;; c = (c + 1) & mask) {
    Cell& cell = cells_[c];
    if (cell.slot == kEmpty) {
      cell = Cell{key, next_slot};
      ++size_;
      inserted = true;
      return next_slot;
    }
    if (cell.key == key) {
      inserted = false;
      return cell.slot;
    }
  }
}

VoxelAccumulator::VoxelAccumulator(double voxel_size_m, int num_channels)
    : voxel_size_m_(voxel_size_m), num_channels_(num_channels) {
  PGFF_CHECK(voxel_size_m > 0.0, "voxel size must be > 0 (got {})", voxel_size_m);
  PGFF_CHECK(num_channels >= 0 && num_channels <= kMaxChannels, "{} channels (at most {})", num_channels,
             kMaxChannels);
}

VoxelAccumulator::Voxel& VoxelAccumulator::VoxelFor(VoxelKey key) {
  PGFF_CHECK(voxels_.size() < VoxelSlotTable::kEmpty, "too many voxels");
  bool inserted = false;
  const std::uint32_t slot = slots_.FindOrInsert(key, static_cast<std::uint32_t>(voxels_.size()), inserted);
  if (inserted) {
    voxels_.emplace_back();
    voxels_.back().key = key;
  }
  return voxels_[slot];
}

void VoxelAccumulator::Merge(Voxel& v, const Eigen::Vector3f& offset_mean, std::uint32_t n,
                             const std::array<float, kMaxChannels>& means,
                             const std::array<std::uint32_t, kMaxChannels>& known) {
  for (int a = 0; a < 3; ++a) v.offset_mean[a] = MergeMean(v.offset_mean[a], v.count, offset_mean[a], n);
  v.count += n;
  for (int c = 0; c < num_channels_; ++c) {
    if (known[c] == 0) continue;
    used_[c] = true;
    v.mean[c] = MergeMean(v.mean[c], v.known[c], means[c], known[c]);
    v.known[c] += known[c];
  }
}

bool VoxelAccumulator::Add(const Eigen::Vector3d& p_world, const std::array<float, kMaxChannels>& channels) {
  const auto index = VoxelIndex(p_world, voxel_size_m_);
  const auto key = index ? PackVoxelKey(*index) : std::nullopt;
  if (!key) return false;
  const Eigen::Vector3f offset = (p_world - index->cast<double>() * voxel_size_m_).cast<float>();
  std::array<std::uint32_t, kMaxChannels> known{};
  for (int c = 0; c < num_channels_; ++c) known[c] = std::isnan(channels[c]) ? 0 : 1;
  Merge(VoxelFor(*key), offset, 1, channels, known);
  return true;
}

std::vector<std::uint32_t> VoxelAccumulator::SlotsInKeyOrder() const {
  // Sorting (key, slot) pairs in place is several times faster than sorting slots through the voxels.
  std::vector<std::pair<VoxelKey, std::uint32_t>> pairs(voxels_.size());
  for (std::uint32_t s = 0; s < pairs.size(); ++s) pairs[s] = {voxels_[s].key, s};
  std::sort(pairs.begin(), pairs.end());
  std::vector<std::uint32_t> order(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) order[k] = pairs[k].second;
  return order;
}

void VoxelAccumulator::Coarsen() {
  VoxelAccumulator coarse(2.0 * voxel_size_m_, num_channels_);
  coarse.slots_.Reserve(voxels_.size() / 4 + 1);
  coarse.used_ = used_;
  // Key order: the merge order, hence the float rounding, does not depend on the hash table.
  for (std::uint32_t s : SlotsInKeyOrder()) {
    const Voxel& fine = voxels_[s];
    const Index3 index = UnpackVoxelKey(fine.key);
    // Arithmetic shift = floor division by 2, also for negative indices.
    const Index3 parent(index[0] >> 1, index[1] >> 1, index[2] >> 1);
    const Eigen::Vector3f shift = ((index - 2 * parent).cast<double>() * voxel_size_m_).cast<float>();
    const auto key = PackVoxelKey(parent);
    PGFF_CHECK(key.has_value(), "coarser voxel index out of range");
    coarse.Merge(coarse.VoxelFor(*key), fine.offset_mean + shift, fine.count, fine.mean, fine.known);
  }
  *this = std::move(coarse);
}

Eigen::Vector3d VoxelAccumulator::Centroid(std::uint32_t slot) const {
  const Voxel& v = voxels_[slot];
  return UnpackVoxelKey(v.key).cast<double>() * voxel_size_m_ + v.offset_mean.cast<double>();
}

float VoxelAccumulator::ChannelMean(std::uint32_t slot, int channel) const {
  const Voxel& v = voxels_[slot];
  return v.known[channel] == 0 ? kUnknown : v.mean[channel];
}

std::size_t VoxelAccumulator::BytesUsed() const {
  return slots_.BytesUsed() + voxels_.capacity() * sizeof(Voxel);
}

void VoxelAccumulator::Clear() {
  *this = VoxelAccumulator(voxel_size_m_, num_channels_);
}

}  // namespace pgff

#include "pgff/mapping/voxel_accumulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"

namespace pgff {
namespace {

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

using Index3 = Eigen::Matrix<std::int64_t, 3, 1>;

/// Running weighted mean: merging n_add samples of mean m_add into n_old samples of mean m_old.
inline float MergeMean(float m_old, std::uint32_t n_old, float m_add, std::uint32_t n_add) {
  const double n = static_cast<double>(n_old) + static_cast<double>(n_add);
  return static_cast<float>(m_old + (static_cast<double>(m_add) - m_old) * (static_cast<double>(n_add) / n));
}

}  // namespace

VoxelAccumulator::VoxelAccumulator(double voxel_size_m, int num_channels)
    : voxel_size_m_(voxel_size_m), num_channels_(num_channels) {
  PGFF_CHECK(voxel_size_m > 0.0, "voxel size must be > 0 (got {})", voxel_size_m);
  PGFF_CHECK(num_channels >= 0 && num_channels <= kMaxChannels, "{} channels (at most {})", num_channels,
             kMaxChannels);
}

std::uint32_t VoxelAccumulator::SlotFor(VoxelKey key) {
  const auto [it, inserted] = slots_.try_emplace(key, static_cast<std::uint32_t>(keys_.size()));
  if (inserted) {
    PGFF_CHECK(keys_.size() < std::numeric_limits<std::uint32_t>::max(), "too many voxels");
    keys_.push_back(key);
    offset_mean_.emplace_back(Eigen::Vector3f::Zero());
    count_.push_back(0);
    for (int c = 0; c < num_channels_; ++c) {
      if (!used_[c]) continue;
      mean_[c].push_back(0.0f);
      known_[c].push_back(0);
    }
  }
  return it->second;
}

void VoxelAccumulator::Merge(std::uint32_t slot, const Eigen::Vector3f& offset_mean, std::uint32_t n,
                             const std::array<float, kMaxChannels>& means,
                             const std::array<std::uint32_t, kMaxChannels>& known) {
  const std::uint32_t n_old = count_[slot];
  for (int a = 0; a < 3; ++a) offset_mean_[slot][a] = MergeMean(offset_mean_[slot][a], n_old, offset_mean[a], n);
  count_[slot] = n_old + n;
  for (int c = 0; c < num_channels_; ++c) {
    if (known[c] == 0) continue;
    if (!used_[c]) {  // first value of this channel: give every voxel an (empty) entry
      used_[c] = true;
      mean_[c].assign(count_.size(), 0.0f);
      known_[c].assign(count_.size(), 0);
    }
    mean_[c][slot] = MergeMean(mean_[c][slot], known_[c][slot], means[c], known[c]);
    known_[c][slot] += known[c];
  }
}

bool VoxelAccumulator::Add(const Eigen::Vector3d& p_world, const std::array<float, kMaxChannels>& channels) {
  const auto index = VoxelIndex(p_world, voxel_size_m_);
  const auto key = index ? PackVoxelKey(*index) : std::nullopt;
  if (!key) return false;
  const Eigen::Vector3f offset = (p_world - index->cast<double>() * voxel_size_m_).cast<float>();
  std::array<std::uint32_t, kMaxChannels> known{};
  for (int c = 0; c < num_channels_; ++c) known[c] = std::isnan(channels[c]) ? 0 : 1;
  Merge(SlotFor(*key), offset, 1, channels, known);
  return true;
}

std::vector<std::uint32_t> VoxelAccumulator::SlotsInKeyOrder() const {
  std::vector<std::uint32_t> order(keys_.size());
  for (std::uint32_t s = 0; s < order.size(); ++s) order[s] = s;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys_[a] < keys_[b]; });
  return order;
}

void VoxelAccumulator::Coarsen() {
  VoxelAccumulator coarse(2.0 * voxel_size_m_, num_channels_);
  coarse.slots_.reserve(slots_.size() / 4 + 1);
  // Key order: the merge order, hence the float rounding, does not depend on the hash table.
  for (std::uint32_t s : SlotsInKeyOrder()) {
    const Index3 fine = UnpackVoxelKey(keys_[s]);
    // Arithmetic shift = floor division by 2, also for negative indices.
    const Index3 parent(fine[0] >> 1, fine[1] >> 1, fine[2] >> 1);
    const Eigen::Vector3f shift = ((fine - 2 * parent).cast<double>() * voxel_size_m_).cast<float>();
    std::array<float, kMaxChannels> means{};
    std::array<std::uint32_t, kMaxChannels> known{};
    for (int c = 0; c < num_channels_; ++c) {
      if (!used_[c]) continue;
      means[c] = mean_[c][s];
      known[c] = known_[c][s];
    }
    const auto key = PackVoxelKey(parent);
    PGFF_CHECK(key.has_value(), "coarser voxel index out of range");
    coarse.Merge(coarse.SlotFor(*key), offset_mean_[s] + shift, count_[s], means, known);
  }
  *this = std::move(coarse);
}

Eigen::Vector3d VoxelAccumulator::Centroid(std::uint32_t slot) const {
  return UnpackVoxelKey(keys_[slot]).cast<double>() * voxel_size_m_ + offset_mean_[slot].cast<double>();
}

float VoxelAccumulator::ChannelMean(std::uint32_t slot, int channel) const {
  if (!used_[channel] || known_[channel][slot] == 0) return kUnknown;
  return mean_[channel][slot];
}

std::size_t VoxelAccumulator::BytesUsed() const {
  // A libstdc++ hash node holds the pair and a next pointer (~24 bytes) plus one bucket pointer.
  std::size_t bytes = slots_.size() * 24 + slots_.bucket_count() * sizeof(void*);
  bytes += keys_.capacity() * sizeof(VoxelKey) + offset_mean_.capacity() * sizeof(Eigen::Vector3f) +
           count_.capacity() * sizeof(std::uint32_t);
  for (int c = 0; c < num_channels_; ++c) {
    bytes += mean_[c].capacity() * sizeof(float) + known_[c].capacity() * sizeof(std::uint32_t);
  }
  return bytes;
}

void VoxelAccumulator::Clear() { *this = VoxelAccumulator(voxel_size_m_, num_channels_); }

}  // namespace pgff

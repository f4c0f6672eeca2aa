#include "pgff/map/voxel_hash_index.h"

#include "pgff/common/error.h"

namespace pgff {

namespace {
constexpr std::size_t kInitialCapacity = 1024;  // a power of two
}  // namespace

VoxelHashIndex::VoxelHashIndex() {
  Clear();
}

void VoxelHashIndex::Clear() {
  entries_.assign(kInitialCapacity, Entry{});
  mask_ = kInitialCapacity - 1;
  size_ = 0;
}

void VoxelHashIndex::Insert(std::uint64_t key, std::uint32_t value) {
  PGFF_CHECK(value != kNotFound, "slot value {} is reserved", value);
  // Load factor at most 1/2 keeps linear-probing chains short.
  if (2 * (size_ + 1) > entries_.size()) Rehash(2 * entries_.size());
  std::size_t i = Home(key);
  while (entries_[i].value != kNotFound) {
    PGFF_CHECK(entries_[i].key != key, "voxel key {} inserted twice", key);
    i = (i + 1) & mask_;
  }
  entries_[i] = Entry{key, value};
  ++size_;
}

bool VoxelHashIndex::Erase(std::uint64_t key) {
  std::size_t hole = Home(key);
  while (true) {
    if (entries_[hole].value == kNotFound) return false;
    if (entries_[hole].key == key) break;
    hole = (hole + 1) & mask_;
  }
  // Backward-shift deletion: move later members of the probe run into the hole when their home bucket
  // does not lie cyclically in (hole, j].
  for (std::size_t j = (hole + 1) & mask_; entries_[j].value != kNotFound; j = (j + 1) & mask_) {
    const std::size_t home = Home(entries_[j].key);
    const bool home_in_between = hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
    if (home_in_between) continue;
    entries_[hole] = entries_[j];
    hole = j;
  }
  entries_[hole] = Entry{};
  --size_;
  return true;
}

void VoxelHashIndex::Rehash(std::size_t capacity) {
  std::vector<Entry> old;
  old.swap(entries_);
  entries_.assign(capacity, Entry{});
  mask_ = capacity - 1;
  size_ = 0;
  for (const Entry& e : old) {
    if (e.value != kNotFound) Insert(e.key, e.value);
  }
}

}  // namespace pgff

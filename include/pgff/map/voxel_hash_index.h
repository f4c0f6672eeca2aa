// The hash behind LocalMap: voxel coordinates -> slot number, open addressing with linear probing and
// backward-shift deletion (no tombstones). Its layout depends only on the sequence of inserts and erases,
// never on pointer values, so every run that performs the same operations sees the same table.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pgff {

class VoxelHashIndex {
 public:
  static constexpr std::uint32_t kNotFound = 0xffffffffu;
  /// Each coordinate is packed into 21 bits: voxel indices in [-2^20, 2^20), i.e. +-524 km at 0.5 m.
  static constexpr std::int32_t kMinCoordinate = -(1 << 20);
  static constexpr std::int32_t kMaxCoordinate = (1 << 20) - 1;

  VoxelHashIndex();

  static bool InRange(const Eigen::Vector3i& voxel) {
    return (voxel.array() >= kMinCoordinate).all() && (voxel.array() <= kMaxCoordinate).all();
  }
  /// Packed key of an in-range voxel.
  static std::uint64_t Key(const Eigen::Vector3i& voxel) {
    const auto field = [](std::int32_t c) { return static_cast<std::uint64_t>(c - kMinCoordinate); };
    return (field(voxel.x()) << 42) | (field(voxel.y()) << 21) | field(voxel.z());
  }

  /// The slot stored for key, or kNotFound.
  std::uint32_t Find(std::uint64_t key) const {
    for (std::size_t i = Home(key);; i = (i + 1) & mask_) {
      const Entry& e = entries_[i];
      if (e.value == kNotFound) return kNotFound;
      if (e.key == key) return e.value;
    }
  }
  /// Stores key -> value; key must not be present and value must not be kNotFound.
  void Insert(std::uint64_t key, std::uint32_t value);
  /// Removes key; returns whether it was present.
  bool Erase(std::uint64_t key);

  std::size_t Size() const { return size_; }
  void Clear();

 private:
  struct Entry {
    std::uint64_t key = 0;
    std::uint32_t value = kNotFound;  // kNotFound marks an empty bucket
  };

  std::size_t Home(std::uint64_t key) const {
    // splitmix64 finaliser: the packed coordinates differ mostly in their low bits of each field.
    key ^= key >> 30;
    key *= 0xbf58476d1ce4e5b9ULL;
    key ^= key >> 27;
    key *= 0x94d049bb133111ebULL;
    key ^= key >> 31;
    return static_cast<std::size_t>(key) & mask_;
  }
  void Rehash(std::size_t capacity);

  std::vector<Entry> entries_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace pgff

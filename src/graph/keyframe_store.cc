// KeyframeStore (keyframes.h): scans in memory up to store_memory_mb, the oldest beyond it in an unlinked
// temporary file (so nothing is left behind however the run ends), read back with pread.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "pgff/common/error.h"
#include "pgff/graph/keyframes.h"

namespace pgff {

namespace {

// The channels in file order; a record is the header then each channel's floats.
std::vector<float> KeyframeScan::*const kChannels[] = {&KeyframeScan::x,
                                                       &KeyframeScan::y,
                                                       &KeyframeScan::z,
                                                       &KeyframeScan::intensity,
                                                       &KeyframeScan::time_offset_s,
                                                       &KeyframeScan::weight,
                                                       &KeyframeScan::surprise,
                                                       &KeyframeScan::consensus};
constexpr std::size_t kNumChannels = sizeof(kChannels) / sizeof(kChannels[0]);

struct RecordHeader {
  std::int64_t start_stamp_ns;
  std::uint64_t input_points, dropped_points;
  std::uint64_t sizes[kNumChannels];
};

}  // namespace

class KeyframeStore::Spill {
 public:
  Spill() {
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    std::string name = (dir / "pgff_keyframes_XXXXXX").string();
    fd_ = ::mkstemp(name.data());
    if (fd_ < 0)
      throw RuntimeError(
          fmt::format("keyframe store: cannot create a temporary file in {} ({}); set TMPDIR or "
                      "keyframes.store_memory_mb: 0",
                      dir.string(), std::strerror(errno)));
    ::unlink(name.c_str());  // the open descriptor keeps it; the name is gone at once
    path_ = name;
  }
  ~Spill() { ::close(fd_); }
  Spill(const Spill&) = delete;
  Spill& operator=(const Spill&) = delete;

  /// Appends the scan; returns its offset.
  std::size_t Append(const KeyframeScan& scan) {
    RecordHeader header{scan.start_stamp_ns, scan.input_points, scan.dropped_points, {}};
    for (std::size_t c = 0; c < kNumChannels; ++c) header.sizes[c] = (scan.*kChannels[c]).size();
    const std::size_t offset = size_;
    Write(&header, sizeof(header));
    for (std::size_t c = 0; c < kNumChannels; ++c) {
      const std::vector<float>& v = scan.*kChannels[c];
      Write(v.data(), v.size() * sizeof(float));
    }
    return offset;
  }

  void Read(std::size_t offset, KeyframeScan& scan) const {
    RecordHeader header;
    ReadAt(&header, sizeof(header), offset);
    offset += sizeof(header);
    scan.start_stamp_ns = header.start_stamp_ns;
    scan.input_points = header.input_points;
    scan.dropped_points = header.dropped_points;
    for (std::size_t c = 0; c < kNumChannels; ++c) {
      std::vector<float>& v = scan.*kChannels[c];
      v.resize(header.sizes[c]);
      ReadAt(v.data(), v.size() * sizeof(float), offset);
      offset += v.size() * sizeof(float);
    }
  }

  std::size_t Bytes() const { return size_; }

 private:
  void Write(const void* data, std::size_t bytes) {
    const char* p = static_cast<const char*>(data);
    while (bytes > 0) {
      const ssize_t n = ::pwrite(fd_, p, bytes, static_cast<off_t>(size_));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw RuntimeError(
            fmt::format("keyframe store: writing the temporary file {} failed after {} bytes ({}); "
                        "free disk space, set TMPDIR or keyframes.store_memory_mb: 0",
                        path_, size_, n < 0 ? std::strerror(errno) : "no space"));
      p += n;
      bytes -= static_cast<std::size_t>(n);
      size_ += static_cast<std::size_t>(n);
    }
  }
  void ReadAt(void* data, std::size_t bytes, std::size_t offset) const {
    char* p = static_cast<char*>(data);
    while (bytes > 0) {
      const ssize_t n = ::pread(fd_, p, bytes, static_cast<off_t>(offset));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw RuntimeError(fmt::format("keyframe store: reading the temporary file {} at byte {} failed ({})",
                                       path_, offset, n < 0 ? std::strerror(errno) : "short file"));
      p += n;
      bytes -= static_cast<std::size_t>(n);
      offset += static_cast<std::size_t>(n);
    }
  }

  int fd_ = -1;
  std::string path_;
  std::size_t size_ = 0;
};

KeyframeStore::KeyframeStore(const KeyframeParams& params) : params_(params) {}
KeyframeStore::~KeyframeStore() = default;

int KeyframeStore::Add(const KeyframeScanSource& source, std::size_t frame_index) {
  scans_.emplace_back(MakeKeyframeScan(source, params_.scan_voxel_size_m));
  spill_offsets_.push_back(0);
  frame_indices_.push_back(frame_index);
  bytes_ += scans_.back()->BytesUsed();
  const double budget_bytes = params_.store_memory_mb * 1024.0 * 1024.0;
  while (params_.store_memory_mb > 0.0 && static_cast<double>(bytes_) > budget_bytes &&
         next_to_spill_ + 1 < scans_.size()) {
    SpillOldest();
  }
  return static_cast<int>(scans_.size()) - 1;
}

void KeyframeStore::SpillOldest() {
  if (!spill_) spill_ = std::make_unique<Spill>();
  std::optional<KeyframeScan>& scan = scans_[next_to_spill_];
  spill_offsets_[next_to_spill_] = spill_->Append(*scan);
  bytes_ -= scan->BytesUsed();
  scan.reset();
  ++spilled_scans_;
  ++next_to_spill_;
}

const KeyframeScan& KeyframeStore::Get(int id, KeyframeScan& buffer) const {
  const std::optional<KeyframeScan>& scan = scans_.at(static_cast<std::size_t>(id));
  if (scan) return *scan;
  spill_->Read(spill_offsets_[static_cast<std::size_t>(id)], buffer);
  return buffer;
}

std::size_t KeyframeStore::SpilledBytes() const {
  return spill_ ? spill_->Bytes() : 0;
}

}  // namespace pgff

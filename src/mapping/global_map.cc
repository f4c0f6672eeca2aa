#include "pgff/mapping/global_map.h"

#include <limits>

#include "pgff/common/error.h"

namespace pgff {
namespace {

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

inline float ValueOr(const std::vector<float>& channel, std::size_t i) {
  return channel.empty() ? kUnknown : channel[i];
}

}  // namespace

GlobalMap::GlobalMap(const GlobalMapParams& params, std::optional<TimeNs> sequence_start_ns)
    : params_(params), sequence_start_ns_(sequence_start_ns), voxels_(params.voxel_size_m, kNumMapChannels) {
  const ValidationErrors errors = params.Validate();
  PGFF_CHECK(errors.empty() && params.voxel_size_m > 0.0, "invalid GlobalMapParams: {} (voxel_size_m {})",
             fmt::join(errors, "; "), params.voxel_size_m);
  stats_.requested_voxel_size_m = params.voxel_size_m;
}

void GlobalMap::Clear() {
  voxels_ = VoxelAccumulator(params_.voxel_size_m, kNumMapChannels);
  stats_ = GlobalMapStats{};
  stats_.requested_voxel_size_m = params_.voxel_size_m;
}

void GlobalMap::Add(const KeyframeScan& scan, const Eigen::Isometry3d& T_world_body) {
  if (!sequence_start_ns_) sequence_start_ns_ = scan.start_stamp_ns;
  // Seconds from the sequence start in double, then float: float seconds keep ~0.1 ms over an hour.
  const double scan_start_s = NsToSeconds(scan.start_stamp_ns - *sequence_start_ns_);
  std::array<float, VoxelAccumulator::kMaxChannels> channels;
  channels.fill(kUnknown);
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    channels[kMapIntensity] = ValueOr(scan.intensity, i);
    channels[kMapTime] =
        scan.time_offset_s.empty() ? kUnknown : static_cast<float>(scan_start_s + scan.time_offset_s[i]);
    channels[kMapWeight] = ValueOr(scan.weight, i);
    channels[kMapSurprise] = ValueOr(scan.surprise, i);
    channels[kMapConsensus] = ValueOr(scan.consensus, i);
    if (!voxels_.Add(T_world_body * scan.Point(i).cast<double>(), channels)) ++stats_.dropped_points;
  }
  ++stats_.keyframes;
  stats_.input_points += scan.Size();
  // Bounded memory: checked per scan, so the map overshoots max_points by at most one scan's points.
  while (voxels_.NumVoxels() > static_cast<std::size_t>(params_.max_points)) {
    voxels_.Coarsen();
    ++stats_.coarsenings;
  }
}

void GlobalMap::Build(const std::vector<KeyframeScan>& scans,
                      const std::vector<Eigen::Isometry3d>& T_world_body) {
  PGFF_CHECK(scans.size() == T_world_body.size(), "{} keyframe scans for {} poses", scans.size(),
             T_world_body.size());
  Clear();
  for (std::size_t k = 0; k < scans.size(); ++k) Add(scans[k], T_world_body[k]);
}

void GlobalMap::Build(const KeyframeStore& store, const std::vector<Eigen::Isometry3d>& T_world_body) {
  PGFF_CHECK(store.Size() == T_world_body.size(), "{} keyframe scans for {} poses", store.Size(),
             T_world_body.size());
  Clear();
  KeyframeScan buffer;
  for (std::size_t k = 0; k < store.Size(); ++k) Add(store.Get(static_cast<int>(k), buffer), T_world_body[k]);
}

AttributedCloud GlobalMap::ToCloud() const {
  const std::vector<std::uint32_t> slots = voxels_.SlotsInKeyOrder();
  AttributedCloud cloud;
  cloud.points.resize(slots.size());
  std::vector<int> channels;  // map channel of each output attribute
  for (int c = 0; c < kNumMapChannels; ++c) {
    if (!voxels_.ChannelUsed(c)) continue;
    if (c != kMapIntensity && !params_.write_attributes) continue;
    channels.push_back(c);
    cloud.attributes.push_back(PointAttribute{kMapChannelNames[c], std::vector<float>(slots.size())});
  }
  // One pass, voxel by voxel: each voxel is read once (one cache line) rather than once per attribute.
  for (std::size_t i = 0; i < slots.size(); ++i) {
    cloud.points[i] = voxels_.Centroid(slots[i]).cast<float>();
    for (std::size_t a = 0; a < channels.size(); ++a) {
      cloud.attributes[a].values[i] = voxels_.ChannelMean(slots[i], channels[a]);
    }
  }
  return cloud;
}

GlobalMapStats GlobalMap::stats() const {
  GlobalMapStats s = stats_;
  s.voxels = voxels_.NumVoxels();
  s.voxel_size_m = voxels_.voxel_size_m();
  s.bytes = voxels_.BytesUsed();
  return s;
}

}  // namespace pgff

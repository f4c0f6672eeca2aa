// Keyframe scans: voxel downsampling by sorting point indices by voxel key (deterministic, no hashing),
// then one centroid per run of equal keys.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "pgff/common/error.h"
#include "pgff/graph/keyframes.h"
#include "pgff/graph/voxel_key.h"

namespace pgff {
namespace {

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

/// The optional channels of the source, full length (NaN where unknown), empty when absent.
struct SourceChannels {
  std::vector<float> intensity, time_offset_s, weight, surprise, consensus;
};

std::vector<float> Scatter(const std::vector<float>& values, const std::vector<std::size_t>* indices,
                           std::size_t n, const char* name) {
  if (values.empty()) return {};
  if (indices == nullptr) {
    PGFF_CHECK(values.size() == n, "{}: {} values for {} points", name, values.size(), n);
    return values;
  }
  PGFF_CHECK(values.size() == indices->size(), "{}: {} values for {} indices", name, values.size(),
             indices->size());
  std::vector<float> full(n, kUnknown);
  for (std::size_t k = 0; k < indices->size(); ++k) {
    PGFF_CHECK((*indices)[k] < n, "{}: index {} beyond {} points", name, (*indices)[k], n);
    full[(*indices)[k]] = values[k];
  }
  return full;
}

SourceChannels GatherChannels(const KeyframeScanSource& source) {
  const Scan& scan = *source.scan;
  const std::size_t n = scan.Size();
  SourceChannels c;
  c.intensity = scan.intensity;
  c.time_offset_s = scan.time_offset_s;
  if (source.weights != nullptr) {
    c.weight = Scatter(source.weights->weight, source.weight_indices, n, "weight");
    c.surprise = Scatter(source.weights->surprise, source.weight_indices, n, "surprise");
    c.consensus = Scatter(source.weights->consensus, source.weight_indices, n, "consensus");
  }
  return c;
}

/// Mean over the points of [begin, end) of order where the channel is known; NaN when none is.
float ChannelMean(const std::vector<float>& channel, const std::vector<std::size_t>& order, std::size_t begin,
                  std::size_t end) {
  double sum = 0.0;
  std::size_t known = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const float v = channel[order[k]];
    if (std::isnan(v)) continue;
    sum += v;
    ++known;
  }
  return known == 0 ? kUnknown : static_cast<float>(sum / static_cast<double>(known));
}

void AppendVoxel(const std::vector<Eigen::Vector3d>& points, const SourceChannels& c,
                 const std::vector<std::size_t>& order, std::size_t begin, std::size_t end,
                 KeyframeScan& out) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t k = begin; k < end; ++k) centroid += points[order[k]];
  centroid /= static_cast<double>(end - begin);
  out.x.push_back(static_cast<float>(centroid.x()));
  out.y.push_back(static_cast<float>(centroid.y()));
  out.z.push_back(static_cast<float>(centroid.z()));
  const auto add = [&](const std::vector<float>& in, std::vector<float>& dst) {
    if (!in.empty()) dst.push_back(ChannelMean(in, order, begin, end));
  };
  add(c.intensity, out.intensity);
  add(c.time_offset_s, out.time_offset_s);
  add(c.weight, out.weight);
  add(c.surprise, out.surprise);
  add(c.consensus, out.consensus);
}

template <typename T>
std::size_t CapacityBytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

std::size_t KeyframeScan::BytesUsed() const {
  return CapacityBytes(x) + CapacityBytes(y) + CapacityBytes(z) + CapacityBytes(intensity) +
         CapacityBytes(time_offset_s) + CapacityBytes(weight) + CapacityBytes(surprise) +
         CapacityBytes(consensus);
}

KeyframeScan MakeKeyframeScan(const KeyframeScanSource& source, double voxel_size_m) {
  PGFF_CHECK(source.scan != nullptr, "KeyframeScanSource without a scan");
  const Scan& scan = *source.scan;
  PGFF_CHECK(scan.CheckConsistent().empty(), "inconsistent scan: {}", scan.CheckConsistent());
  const SourceChannels channels = GatherChannels(source);

  KeyframeScan out;
  out.start_stamp_ns = scan.start_stamp_ns;
  out.input_points = scan.Size();
  std::vector<Eigen::Vector3d> points(scan.Size());
  std::vector<VoxelKey> keys(scan.Size(), 0);
  std::vector<std::size_t> order;
  order.reserve(scan.Size());
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    points[i] = source.T_body_lidar * scan.points_lidar[i].cast<double>();
    if (!points[i].allFinite()) continue;
    if (voxel_size_m > 0.0) {
      const auto index = VoxelIndex(points[i], voxel_size_m);
      const auto key = index ? PackVoxelKey(*index) : std::nullopt;
      if (!key) continue;
      keys[i] = *key;
    }
    order.push_back(i);
  }
  out.dropped_points = scan.Size() - order.size();
  // Stable: equal keys keep the input order, so the channel sums are always taken in the same order.
  if (voxel_size_m > 0.0) {
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  }
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin + 1;
    while (voxel_size_m > 0.0 && end < order.size() && keys[order[end]] == keys[order[begin]]) ++end;
    AppendVoxel(points, channels, order, begin, end, out);
    begin = end;
  }
  for (auto* v : {&out.x, &out.y, &out.z, &out.intensity, &out.time_offset_s, &out.weight, &out.surprise,
                  &out.consensus}) {
    v->shrink_to_fit();
  }
  return out;
}

}  // namespace pgff

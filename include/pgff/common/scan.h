// One LiDAR sweep as a struct of arrays (DESIGN.md 1.3): every per-point vector is index-aligned with
// points_lidar. Optional attributes are empty when the source does not provide them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pgff/common/time.h"

namespace pgff {

struct Scan {
  /// Stamp of the start of the sweep; per-point times are offsets from it.
  TimeNs start_stamp_ns = 0;
  /// Duration of the sweep in seconds (0 when unknown), so end stamp = start + duration.
  double duration_s = 0.0;

  /// Point positions in the LiDAR frame, metres.
  std::vector<Eigen::Vector3f> points_lidar;
  /// Per-point time offset from start_stamp_ns in seconds; empty when the source has none.
  std::vector<float> time_offset_s;
  /// Per-point intensity / reflectance as delivered by the source (unit depends on the sensor); may be empty.
  std::vector<float> intensity;
  /// Per-point laser ring (beam) index; may be empty.
  std::vector<std::uint16_t> ring;

  std::size_t Size() const { return points_lidar.size(); }
  bool Empty() const { return points_lidar.empty(); }
  bool HasTime() const { return !time_offset_s.empty(); }
  bool HasIntensity() const { return !intensity.empty(); }
  bool HasRing() const { return !ring.empty(); }
  TimeNs EndStampNs() const { return start_stamp_ns + SecondsToNs(duration_s); }

  void Reserve(std::size_t n);
  /// Keeps the points whose keep[i] is true, in order, in every attribute.
  void Filter(const std::vector<bool>& keep);
  /// Empty string when all present attributes have the size of points_lidar; otherwise what is wrong.
  std::string CheckConsistent() const;
};

/// Per-point PGFF outputs, index-aligned with the scan they were computed for (eqs 7, 13, 19).
struct PointWeights {
  std::vector<float> surprise;   ///< S_i >= 0 (eq 7)
  std::vector<float> consensus;  ///< C_i in [0, 1] (Algorithm 1 line 19)
  std::vector<float> weight;     ///< w_i = (1 + alpha_S S_i) C_i^beta (eq 19)
  std::vector<bool> evaluated;   ///< whether lazy evaluation (S_i > S_min) ran the particles for the point
};

}  // namespace pgff

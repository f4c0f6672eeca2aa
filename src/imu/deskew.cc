#include "pgff/imu/deskew.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "pgff/common/error.h"

namespace pgff {
namespace {

/// Index of the entry whose interval [stamp_k, stamp_k+1) contains t, clamped to the first / last entry.
std::size_t EntryIndex(const std::vector<ImuPoseSample>& poses, TimeNs t_ns) {
  const auto it = std::upper_bound(poses.begin(), poses.end(), t_ns,
                                   [](TimeNs t, const ImuPoseSample& p) { return t < p.stamp_ns; });
  return it == poses.begin() ? 0 : static_cast<std::size_t>(it - poses.begin()) - 1;
}

bool Outside(const std::vector<ImuPoseSample>& poses, TimeNs t_ns) {
  return t_ns < poses.front().stamp_ns || t_ns > poses.back().stamp_ns;
}

}  // namespace

Eigen::Isometry3d InterpolatePose(const std::vector<ImuPoseSample>& poses, TimeNs t_ns) {
  PGFF_CHECK(!poses.empty(), "no IMU poses");
  return PoseAt(poses[EntryIndex(poses, t_ns)], t_ns);
}

DeskewStats DeskewToScanEnd(Scan& scan, const std::vector<ImuPoseSample>& poses,
                            const Eigen::Isometry3d& T_imu_lidar, TimeNs scan_end_ns) {
  DeskewStats stats;
  if (!scan.HasTime()) {
    stats.reason = "scan has no per-point time";
    return stats;
  }
  PGFF_CHECK(!poses.empty(), "deskew without IMU poses");
  PGFF_CHECK(scan.time_offset_s.size() == scan.Size(), "{} times for {} points", scan.time_offset_s.size(),
             scan.Size());
  // p_end = T_end_i p_i with T_end_i = (T_world_imu(t_end) T_imu_lidar)^-1 T_world_imu(t_i) T_imu_lidar,
  // computed once per distinct point time (a Velodyne firing shares one time over all its lasers).
  const Eigen::Isometry3d T_lidarend_world = (InterpolatePose(poses, scan_end_ns) * T_imu_lidar).inverse();
  Eigen::Isometry3d T_lidarend_lidar = Eigen::Isometry3d::Identity();
  TimeNs cached_t_ns = 0;
  bool cached_outside = false, have_cache = false;
  double sum_correction_m = 0.0;
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    const TimeNs t_ns = scan.start_stamp_ns + SecondsToNs(scan.time_offset_s[i]);
    if (!have_cache || t_ns != cached_t_ns) {
      T_lidarend_lidar = T_lidarend_world * InterpolatePose(poses, t_ns) * T_imu_lidar;
      cached_t_ns = t_ns;
      cached_outside = Outside(poses, t_ns);
      have_cache = true;
    }
    const Eigen::Vector3d p_raw = scan.points_lidar[i].cast<double>();
    const Eigen::Vector3d p_end = T_lidarend_lidar * p_raw;
    const double correction_m = (p_end - p_raw).norm();
    stats.max_correction_m = std::max(stats.max_correction_m, correction_m);
    sum_correction_m += correction_m;
    if (cached_outside) ++stats.points_extrapolated;
    scan.points_lidar[i] = p_end.cast<float>();
  }
  stats.deskewed = true;
  stats.points = scan.Size();
  stats.mean_correction_m = stats.points > 0 ? sum_correction_m / static_cast<double>(stats.points) : 0.0;
  return stats;
}

void SynthesizePointTimesFromAzimuth(Scan& scan, double sweep_duration_s, bool clockwise) {
  PGFF_CHECK(sweep_duration_s > 0.0, "sweep duration must be > 0 (got {})", sweep_duration_s);
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  constexpr double kAzimuthJitterRad = 0.05;  // azimuth may fall back this much without a new turn
  struct RingState {
    double first_azimuth_rad = 0.0;
    double last_turned_rad = 0.0;
  };
  std::unordered_map<std::uint16_t, RingState> rings;
  scan.time_offset_s.assign(scan.Size(), 0.0f);
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    const Eigen::Vector3f& p = scan.points_lidar[i];
    const double azimuth_rad = std::atan2(static_cast<double>(p.y()), static_cast<double>(p.x()));
    const std::uint16_t ring = scan.HasRing() ? scan.ring[i] : 0;
    const auto [it, is_first] = rings.try_emplace(ring, RingState{azimuth_rad, 0.0});
    RingState& r = it->second;
    if (is_first) continue;
    const double delta = clockwise ? r.first_azimuth_rad - azimuth_rad : azimuth_rad - r.first_azimuth_rad;
    // Angle turned: the branch in [last - jitter, last - jitter + 2 pi), the spin being monotonic.
    const double base = r.last_turned_rad - kAzimuthJitterRad;
    const double turned = delta - kTwoPi * std::floor((delta - base) / kTwoPi);
    r.last_turned_rad = std::max(r.last_turned_rad, turned);
    scan.time_offset_s[i] = static_cast<float>(std::max(0.0, turned) / kTwoPi * sweep_duration_s);
  }
  if (scan.duration_s == 0.0) scan.duration_s = sweep_duration_s;
}

}  // namespace pgff

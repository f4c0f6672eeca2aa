// Motion compensation of a sweep (FAST-LIO2 `ImuProcess::UndistortPcl`, backward-propagation part): every
// point is moved from the LiDAR frame at its own time into the LiDAR frame at the scan end, so that the
// filter estimates the state at the scan end.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pgff/common/scan.h"
#include "pgff/imu/propagation.h"

namespace pgff {

struct DeskewStats {
  bool deskewed = false;
  std::string reason;                   ///< why not, when deskewed is false
  std::size_t points = 0;               ///< points moved
  std::size_t points_extrapolated = 0;  ///< points outside the poses' time span (motion of the nearest entry)
  double max_correction_m = 0.0;        ///< largest |p_end - p_raw| in the LiDAR frame
  double mean_correction_m = 0.0;
};

/// Backward propagation: with T_world_imu(t) from PoseAt (constant rate and acceleration within each IMU
/// interval), point i captured at t_i = scan.start_stamp_ns + time_offset_s[i] becomes
///   p_end = T_imu_lidar^-1 T_world_imu(t_end)^-1 T_world_imu(t_i) T_imu_lidar p_i,
/// FAST-LIO2's P_comp = R_LI^T (R_end^T (R_i (R_LI P_i + t_LI) + T_ei) - t_LI). Only relative motion
/// within the sweep matters, so the poses may come from the propagation before the update.
/// poses: ordered by stamp, non-empty (checked), normally Propagate's from the previous scan end to
/// scan_end_ns. Per-point times are left as they are. A scan without per-point time is left untouched and
/// the stats say so (azimuth synthesis, below, is the caller's choice).
DeskewStats DeskewToScanEnd(Scan& scan, const std::vector<ImuPoseSample>& poses,
                            const Eigen::Isometry3d& T_imu_lidar, TimeNs scan_end_ns);

/// T_world_imu at t from the entry whose interval contains t (the first or last entry outside the span).
Eigen::Isometry3d InterpolatePose(const std::vector<ImuPoseSample>& poses, TimeNs t_ns);

/// Per-point time from the azimuth, for scans without a time field (KITTI's Velodyne HDL-64E logs; as
/// FAST-LIO2's `velodyne_handler`). The sensor spins at 2 pi / sweep_duration_s, clockwise seen from
/// above (Velodyne) or counter-clockwise. Per ring (or over the whole scan when the ring field is
/// empty) the first point in storage order is the sweep start (t = 0); a point's time is the azimuth
/// turned since then in the spin direction, counted from the ring's latest point on: an azimuth behind
/// it by more than 0.05 rad is on the next turn (so the overlap at the end of a sweep gets t slightly
/// above the sweep duration, missing stretches of up to a turn are fine, and azimuth jitter does not add a
/// spurious turn as it does in FAST-LIO2). Points must be in firing order within a ring. Sets duration_s
/// to sweep_duration_s when it is 0.
void SynthesizePointTimesFromAzimuth(Scan& scan, double sweep_duration_s, bool clockwise);

}  // namespace pgff

// Folders with one point-cloud file per scan, sorted by file name:
//   ply-dir  *.ply, pcd-dir  *.pcd   read with Open3D's tensor reader, which keeps custom attributes:
//            x y z; intensity from "intensity" | "reflectance" | "remission"; ring from "ring" | "channel" |
//            "laser_id"; per-point time from the first of "time", "t", "timestamp", "time_stamp"
//   bin-dir  *.bin in the KITTI layout (float32 x y z reflectance) without times.txt/velodyne/
// Per-point time: the unit (s, ms, us, ns) is decided once, on the first scan: the unit in which the
// values read as a UNIX time (2001..2286) if one does, else from the spread of the values (a sweep lasts
// 10 ms .. 1.5 s: the unit that puts the spread there; else the one closest to 0.1 s;
// LoaderOptions::point_time_unit overrides it) and the values are absolute when they exceed 1e8 s
// (UNIX time), relative otherwise;
// SequenceInfo::point_time_note says what was found. Offsets are made relative to each scan's earliest
// point, which also sets the scan start (absolute) or shifts it from the frame stamp (relative, e.g. times
// relative to the sweep end, which are negative).
// Frame stamps: from numeric file names (StampFromFileName: 10/13/16/19 digits = s/ms/us/ns, or decimal
// seconds; the stamp is taken as the sweep start), else times.txt beside the files (line k = file k), else
// 10 Hz from 0 with a warning. bin-dir with LoaderOptions::synthesize_point_time sweeps one period from the
// stamp (AzimuthTimeOffsets).
// Beside the files, optional:
//   imu.csv      header "stamp_ns,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z" (ns, rad/s, m/s^2, IMU frame;
//                the sim format's imu.csv)
//   T_imu_lidar.txt  4x4 row-major extrinsic (identity when absent)
//   poses_tum.txt or poses.txt  ground truth T_world_body: TUM (interpolated to each sweep end) or KITTI 3x4
//                (line k = scan k)
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgff/loaders/open_sequence.h"

namespace pgff::loaders {

enum class TimeUnit { kSeconds, kMilliseconds, kMicroseconds, kNanoseconds };

struct PointTimeConvention {
  std::string field;  ///< attribute name it was read from
  TimeUnit unit = TimeUnit::kSeconds;
  bool absolute = false;  ///< UNIX time rather than an offset within the scan
  double spread_s = 0.0;  ///< max - min of the first scan, in seconds
  bool forced = false;    ///< the unit was given, not detected
  bool expected = false;  ///< the unit the field's name and type imply, which the values did not contradict

  double SecondsPerUnit() const;
  /// e.g. "field 'time_stamp': nanoseconds, relative to the scan (spread 0.0999 s on the first scan)".
  std::string Describe() const;
};

/// Unit and origin of per-point time values (see above), or with the unit given (`forced`, the
/// --point-time-unit option: a detector cannot tell ns within a packet from us within a sweep); nullopt for
/// an empty list. `expected` is the unit a typed field implies (a PointCloud2 "t" uint32 is ns by the
/// driver's definition): taken unless the values contradict it (a spread longer than any sweep, or values
/// beyond any UNIX time), which settles the packet/sweep ambiguity the spread alone cannot.
std::optional<PointTimeConvention> DetectPointTimeConvention(const std::vector<double>& values,
                                                             const std::string& field,
                                                             std::optional<TimeUnit> forced = std::nullopt,
                                                             std::optional<TimeUnit> expected = std::nullopt);

/// "s", "ms", "us", "ns" -> the unit; "auto" -> nullopt; throws InputError otherwise.
std::optional<TimeUnit> ParseTimeUnit(const std::string& name);

/// Opens a ply-dir, pcd-dir or bin-dir folder (`format` says which).
std::unique_ptr<SequenceSource> OpenPointCloudFolder(const std::filesystem::path& dir,
                                                     const std::string& format, const LoaderOptions& options);

}  // namespace pgff::loaders

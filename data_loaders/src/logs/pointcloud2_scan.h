// sensor_msgs/PointCloud2 <-> Scan. The field names and per-point time conventions of the common drivers
// (x/y/z float32 or float64; the first of the names below for each attribute):
//   intensity  "intensity" | "reflectivity" | "signal"            any numeric type, as float
//   ring       "ring" | "channel" | "laser_id" | "line"           any integer type, 0..65535
//   time       "time"         float32 s from the header stamp     velodyne_pointcloud
//              "t"            uint32 ns from the header stamp     ouster_ros
//              "timestamp"    float64 absolute s (Hesai, RoboSense) or ns (livox_ros_driver2)
//              "time_stamp"   uint32 ns from the scan start       nebula
//              "offset_time"  uint32 ns from the header stamp     livox_ros_driver2
//              "time_offset"  float s / integer ns
// The unit is the one the type implies (float: s, integer: ns) unless the values contradict it
// (DetectPointTimeConvention), and values that read as UNIX times (~1.7e9 s, ~1.7e18 ns) are absolute;
// others are offsets from the header stamp. PointCloud2Options overrides the field and the unit.
// Scan::start_stamp_ns is the earliest point time, so offsets are >= 0, and duration_s their span; without
// point time the header stamp is the start and the duration 0. Drivers differ on whether the header stamp
// is the sweep start or end: ScanConversion::time_note says which this cloud's was. Relative times that
// span less than 10 ms on points covering most of a turn restart with every packet (nebula's VLP-16
// "time_stamp" in ../shared/data: 0 .. 1.33 ms): unless the options name the field they are ignored, with
// a note, rather than taken as offsets within the sweep.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "msgs/ros_messages.h"
#include "pgff/common/scan.h"
#include "pgff/common/time.h"
#include "pgff/loaders/point_cloud_folder.h"

namespace pgff::loaders {

/// The per-point time field names tried, in order, when PointCloud2Options::time_field is empty.
const std::vector<std::string>& PointCloud2TimeFieldNames();

struct PointCloud2Options {
  std::string time_field;             ///< "" = the first of PointCloud2TimeFieldNames() present
  std::optional<TimeUnit> time_unit;  ///< nullopt = from the field type and values
  bool drop_origin_points = true;     ///< (0,0,0) is what several drivers emit for "no return"
};

struct ScanConversion {
  Scan scan;
  /// e.g. "field 't': nanoseconds (from the field type), relative to the scan (spread 0.0999 s ...);
  /// header stamp = sweep start", or "no per-point time: header stamp taken as the sweep start".
  std::string time_note;
  std::optional<PointTimeConvention> time_convention;  ///< nullopt without per-point time
  std::size_t dropped_non_finite = 0;  ///< NaN / inf in x, y, z or the time (organised clouds' holes)
  std::size_t dropped_origin = 0;      ///< exactly (0,0,0)
  std::size_t trailing_bytes = 0;      ///< data after height * row_step (ignored)
};

/// Decodes a cloud; throws InputError naming `what` (file + message index + topic) and the field for a bad
/// layout (CheckPointCloud2Layout), missing or non-float x/y/z, a non-integer ring or one outside 0..65535.
ScanConversion ToScan(const msgs::PointCloud2& cloud, const PointCloud2Options& options,
                      const std::string& what);

/// The velodyne_pointcloud layout (packed, little-endian, height 1): x y z intensity float32, ring uint16,
/// time float32 s from `header_stamp_ns`; intensity, ring and time only when the scan has them.
msgs::PointCloud2 FromScan(const Scan& scan, TimeNs header_stamp_ns, std::string frame_id);

}  // namespace pgff::loaders

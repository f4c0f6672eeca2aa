#include "logs/pointcloud2_scan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "logs/azimuth.h"
#include "logs/pointcloud2_layout.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

using msgs::PointFieldType;

const std::vector<std::string> kIntensityNames = {"intensity", "reflectivity", "signal"};
const std::vector<std::string> kRingNames = {"ring", "channel", "laser_id", "line"};
constexpr double kMaxRing = 65535.0;
// Times spanning less than a sweep can last (10 ms) on points covering most of a turn are per packet.
constexpr double kMinSweepSpanS = 0.01, kSweepCoverage = 0.5;
constexpr TimeNs kStampMatchNs = 1'000'000;  // a header stamp within 1 ms of a point is "at" it
// ROS stamps are uint32 seconds, so no absolute point time lies beyond 2^32 s, and no point is a day away
// from its header stamp; outside these bounds the nanosecond arithmetic below would overflow.
constexpr double kMaxAbsoluteTimeS = 4294967296.0, kMaxRelativeTimeS = 86400.0;

struct CloudFields {
  FieldAccess x, y, z;
  std::optional<FieldAccess> intensity, ring, time;
};

// Points kept, with their raw time values (unit not yet known).
struct DecodedPoints {
  Scan scan;
  std::vector<double> times;
  std::size_t non_finite = 0, origin = 0;
};

FieldAccess RequireCoordinate(const msgs::PointCloud2& cloud, const std::string& name,
                              const std::string& what) {
  const std::optional<FieldAccess> field = FindField(cloud, {name});
  if (!field)
    throw InputError(fmt::format("{}: PointCloud2 has no field '{}', expected x, y, z", what, name));
  if (!IsFloatType(field->type)) {
    throw InputError(fmt::format("{}: PointCloud2 field '{}' is {}, expected float32 or float64", what, name,
                                 PointFieldTypeName(static_cast<std::uint8_t>(field->type))));
  }
  return *field;
}

std::optional<FieldAccess> TimeField(const msgs::PointCloud2& cloud, const PointCloud2Options& options,
                                     const std::string& what) {
  if (options.time_field.empty()) return FindField(cloud, PointCloud2TimeFieldNames());
  std::optional<FieldAccess> field = FindField(cloud, {options.time_field});
  if (!field) {
    std::string names;
    for (const msgs::PointField& f : cloud.fields) names += (names.empty() ? "" : " ") + f.name;
    throw InputError(fmt::format("{}: PointCloud2 has no time field '{}' (given in the options); fields: {}",
                                 what, options.time_field, names));
  }
  return field;
}

CloudFields LocateFields(const msgs::PointCloud2& cloud, const PointCloud2Options& options,
                         const std::string& what) {
  CloudFields f{RequireCoordinate(cloud, "x", what), RequireCoordinate(cloud, "y", what),
                RequireCoordinate(cloud, "z", what), FindField(cloud, kIntensityNames),
                FindField(cloud, kRingNames),        TimeField(cloud, options, what)};
  if (f.ring && IsFloatType(f.ring->type)) {
    throw InputError(fmt::format("{}: PointCloud2 ring field '{}' is {}, expected an integer type", what,
                                 f.ring->name, PointFieldTypeName(static_cast<std::uint8_t>(f.ring->type))));
  }
  return f;
}

std::uint16_t RingValue(double value, std::size_t index, const std::string& name, const std::string& what) {
  if (value < 0.0 || value > kMaxRing) {
    throw InputError(
        fmt::format("{}: PointCloud2 point {}: {} = {}, expected 0..65535", what, index, name, value));
  }
  return static_cast<std::uint16_t>(value);
}

DecodedPoints DecodePoints(const msgs::PointCloud2& cloud, const CloudFields& f,
                           const PointCloud2Options& options, const std::string& what) {
  DecodedPoints out;
  const bool be = cloud.is_bigendian;
  out.scan.Reserve(std::size_t{cloud.width} * cloud.height);
  ForEachPoint(cloud, [&](std::size_t index, const std::uint8_t* point) {
    const Eigen::Vector3d p(ReadFieldValue(point, f.x, be), ReadFieldValue(point, f.y, be),
                            ReadFieldValue(point, f.z, be));
    const double t = f.time ? ReadFieldValue(point, *f.time, be) : 0.0;
    if (!p.allFinite() || !std::isfinite(t)) {
      ++out.non_finite;
      return;
    }
    if (options.drop_origin_points && p.isZero(0.0)) {
      ++out.origin;
      return;
    }
    out.scan.points_lidar.push_back(p.cast<float>());
    if (f.intensity)
      out.scan.intensity.push_back(static_cast<float>(ReadFieldValue(point, *f.intensity, be)));
    if (f.ring)
      out.scan.ring.push_back(RingValue(ReadFieldValue(point, *f.ring, be), index, f.ring->name, what));
    if (f.time) out.times.push_back(t);
  });
  return out;
}

// Where the header stamp sits relative to the points: the drivers' "stamp = sweep start" or "= sweep end".
std::string HeaderPlacement(TimeNs header_ns, TimeNs first_ns, TimeNs last_ns) {
  const TimeNs tolerance_ns =
      last_ns > first_ns ? std::min(kStampMatchNs, (last_ns - first_ns) / 4) : kStampMatchNs;
  const auto ms = [](TimeNs ns) { return static_cast<double>(ns) * 1e-6; };
  if (std::abs(header_ns - first_ns) <= tolerance_ns) return "header stamp = sweep start (first point)";
  if (std::abs(header_ns - last_ns) <= tolerance_ns) return "header stamp = sweep end (last point)";
  if (header_ns < first_ns)
    return fmt::format("header stamp {:.3f} ms before the first point", ms(first_ns - header_ns));
  if (header_ns > last_ns)
    return fmt::format("header stamp {:.3f} ms after the last point", ms(header_ns - last_ns));
  return fmt::format("header stamp inside the sweep, {:.3f} ms after the first point",
                     ms(header_ns - first_ns));
}

void SetNoTime(ScanConversion& out, TimeNs header_ns, const std::string& why) {
  out.scan.start_stamp_ns = header_ns;
  out.scan.duration_s = 0.0;
  out.scan.time_offset_s.clear();
  out.time_note = why + ": header stamp taken as the sweep start, duration 0";
}

void CheckTimeRange(double min_s, double max_s, bool absolute, const FieldAccess& field,
                    const std::string& what) {
  const bool in_range = absolute ? min_s >= 0.0 && max_s <= kMaxAbsoluteTimeS
                                 : min_s >= -kMaxRelativeTimeS && max_s <= kMaxRelativeTimeS;
  if (!in_range) {
    throw InputError(fmt::format("{}: field '{}': point times from {} to {} s, expected {}", what, field.name, min_s,
                                 max_s, absolute ? "UNIX times in [0, 2^32] s" : "within a day of the header stamp"));
  }
}

void SetTiming(ScanConversion& out, const std::vector<double>& times, const FieldAccess& field,
               TimeNs header_ns, const PointCloud2Options& options, const std::string& what) {
  const std::optional<TimeUnit> expected =
      IsFloatType(field.type) ? TimeUnit::kSeconds : TimeUnit::kNanoseconds;
  out.time_convention = DetectPointTimeConvention(times, field.name, options.time_unit, expected);
  const PointTimeConvention& c = *out.time_convention;
  if (c.absolute && field.type == PointFieldType::kFloat32) {
    // float32 holds a UNIX time in seconds to 128 s: no use as a point time.
    SetNoTime(out, header_ns,
              fmt::format("field '{}' holds absolute times as float32 (128 s resolution)", field.name));
    return;
  }
  const double coverage = AzimuthCoverage(out.scan.points_lidar);
  if (!c.absolute && options.time_field.empty() && c.spread_s < kMinSweepSpanS &&
      coverage >= kSweepCoverage) {
    // Seen in nebula's VLP-16 clouds: "time_stamp" restarts with every packet (0 .. 1.33 ms).
    SetNoTime(
        out, header_ns,
        fmt::format("field '{}' spans {:.3f} ms while the points cover {:.0f}% of a turn: times per packet, "
                    "not per sweep; ignored (name the field in the options to keep it)",
                    field.name, 1e3 * c.spread_s, 100.0 * coverage));
    return;
  }
  const auto [min_it, max_it] = std::minmax_element(times.begin(), times.end());
  const double f = c.SecondsPerUnit();
  CheckTimeRange(*min_it * f, *max_it * f, c.absolute, field, what);
  const double ns_per_unit = std::round(f * 1e9);
  const TimeNs min_ns = std::llround(*min_it * ns_per_unit);
  out.scan.start_stamp_ns = c.absolute ? min_ns : header_ns + min_ns;
  out.scan.duration_s = (*max_it - *min_it) * f;
  out.scan.time_offset_s.resize(times.size());
  for (std::size_t i = 0; i < times.size(); ++i)
    out.scan.time_offset_s[i] = static_cast<float>((times[i] - *min_it) * f);
  out.time_note = fmt::format("{}; {}", c.Describe(),
                              HeaderPlacement(header_ns, out.scan.start_stamp_ns, out.scan.EndStampNs()));
}

void AddField(msgs::PointCloud2& cloud, const std::string& name, PointFieldType type) {
  cloud.fields.push_back({name, cloud.point_step, static_cast<std::uint8_t>(type), 1});
  cloud.point_step += static_cast<std::uint32_t>(PointFieldSize(static_cast<std::uint8_t>(type)));
}

template <typename T>
std::uint8_t* Put(std::uint8_t* out, T value) {
  std::memcpy(out, &value, sizeof(T));
  return out + sizeof(T);
}

}  // namespace

const std::vector<std::string>& PointCloud2TimeFieldNames() {
  static const std::vector<std::string> names = {"time",       "t",           "timestamp",
                                                 "time_stamp", "offset_time", "time_offset"};
  return names;
}

ScanConversion ToScan(const msgs::PointCloud2& cloud, const PointCloud2Options& options,
                      const std::string& what) {
  CheckPointCloud2Layout(cloud, what);
  const CloudFields fields = LocateFields(cloud, options, what);
  DecodedPoints points = DecodePoints(cloud, fields, options, what);
  ScanConversion out;
  out.scan = std::move(points.scan);
  out.dropped_non_finite = points.non_finite;
  out.dropped_origin = points.origin;
  out.trailing_bytes = cloud.data.size() - std::size_t{cloud.row_step} * cloud.height;
  if (!fields.time) {
    SetNoTime(out, cloud.header.stamp_ns, "no per-point time");
  } else if (points.times.empty()) {
    SetNoTime(out, cloud.header.stamp_ns, "no valid point");
  } else {
    SetTiming(out, points.times, *fields.time, cloud.header.stamp_ns, options, what);
  }
  return out;
}

msgs::PointCloud2 FromScan(const Scan& scan, TimeNs header_stamp_ns, std::string frame_id) {
  PGFF_CHECK(scan.CheckConsistent().empty(), "FromScan: {}", scan.CheckConsistent());
  msgs::PointCloud2 cloud;
  cloud.header.stamp_ns = header_stamp_ns;
  cloud.header.frame_id = std::move(frame_id);
  for (const char* name : {"x", "y", "z"}) AddField(cloud, name, PointFieldType::kFloat32);
  if (scan.HasIntensity()) AddField(cloud, "intensity", PointFieldType::kFloat32);
  if (scan.HasRing()) AddField(cloud, "ring", PointFieldType::kUint16);
  if (scan.HasTime()) AddField(cloud, "time", PointFieldType::kFloat32);
  cloud.height = 1;
  cloud.width = static_cast<std::uint32_t>(scan.Size());
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = true;
  cloud.data.resize(cloud.row_step);
  // velodyne_pointcloud's "time" is relative to the header stamp, which need not be the sweep start.
  const double start_after_header_s = NsToSeconds(scan.start_stamp_ns - header_stamp_ns);
  std::uint8_t* out = cloud.data.data();
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) out = Put(out, scan.points_lidar[i][axis]);
    if (scan.HasIntensity()) out = Put(out, scan.intensity[i]);
    if (scan.HasRing()) out = Put(out, scan.ring[i]);
    if (scan.HasTime()) out = Put(out, static_cast<float>(scan.time_offset_s[i] + start_after_header_s));
  }
  return cloud;
}

}  // namespace pgff::loaders

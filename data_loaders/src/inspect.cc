// Statistics of a sequence as delivered (inspect.h).
#include "pgff/loaders/inspect.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

constexpr double kFrameGapFactor = 1.5, kImuGapFactor = 2.0;
constexpr double kBigImuGapS = 0.1, kBigImuGapFactor = 10.0;
constexpr double kShortSweepS = 0.02, kLongSweepS = 0.5;  // 50 Hz .. 2 Hz spinning sensors

template <typename T>
T Median(std::vector<T> values) {
  if (values.empty()) return T{};
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2),
                   values.end());
  return values[values.size() / 2];
}

// What is gathered frame by frame; the report is derived from it at the end.
struct Accumulator {
  std::vector<std::size_t> points;
  std::vector<TimeNs> starts;
  std::vector<double> imu_dt_s;
  bool have_imu = false,
       have_gt = false;  // plain flags: GCC 12 misreads std::optional here (-Wmaybe-uninitialized)
  TimeNs last_imu = 0, first_imu = 0;
  Eigen::Vector3d accel_sum = Eigen::Vector3d::Zero();
  std::size_t accel_count = 0;
  Eigen::Vector3d last_gt_position = Eigen::Vector3d::Zero();
  TimeNs last_end = 0;
};

void AddFrame(const Frame& frame, Accumulator& acc, InspectReport& r) {
  const Scan& scan = frame.scan;
  acc.points.push_back(scan.Size());
  acc.starts.push_back(scan.start_stamp_ns);
  acc.last_end = std::max(acc.last_end, scan.EndStampNs());
  std::size_t bad = 0;
  for (const Eigen::Vector3f& p : scan.points_lidar) bad += p.allFinite() ? 0 : 1;
  r.non_finite_points += bad;
  r.frames_with_non_finite += bad > 0 ? 1 : 0;
  r.frames_with_point_time += scan.HasTime() ? 1 : 0;
  r.sweep_min_s = r.frames == 0 ? scan.duration_s : std::min(r.sweep_min_s, scan.duration_s);
  r.sweep_max_s = std::max(r.sweep_max_s, scan.duration_s);
  if (r.frames > 0 && frame.imu.empty() && r.info.has_imu) ++r.frames_without_imu;
  for (const ImuSample& s : frame.imu) {
    if (acc.have_imu) acc.imu_dt_s.push_back(NsToSeconds(s.stamp_ns - acc.last_imu));
    if (!acc.have_imu) acc.first_imu = s.stamp_ns;
    if (s.stamp_ns - acc.first_imu <= kNsPerSecond) acc.accel_sum += s.accel_mps2, ++acc.accel_count;
    acc.last_imu = s.stamp_ns;
    acc.have_imu = true;
  }
  r.imu_samples += frame.imu.size();
  if (frame.T_world_body_gt) {
    const Eigen::Vector3d position = frame.T_world_body_gt->translation();
    if (acc.have_gt) r.ground_truth_path_m += (position - acc.last_gt_position).norm();
    acc.last_gt_position = position;
    acc.have_gt = true;
    ++r.frames_with_ground_truth;
  }
  ++r.frames;
}

void Summarise(const Accumulator& acc, InspectReport& r) {
  if (r.frames == 0) return;
  r.points_min = *std::min_element(acc.points.begin(), acc.points.end());
  r.points_max = *std::max_element(acc.points.begin(), acc.points.end());
  r.points_median = Median(acc.points);
  for (std::size_t n : acc.points) r.points_total += n;
  r.duration_s = NsToSeconds(acc.last_end - acc.starts.front());
  std::vector<TimeNs> spacing;
  for (std::size_t i = 1; i < acc.starts.size(); ++i) spacing.push_back(acc.starts[i] - acc.starts[i - 1]);
  const TimeNs period = Median(spacing);
  if (period > 0) r.scan_rate_hz = 1.0 / NsToSeconds(period);
  for (TimeNs s : spacing)
    r.frame_gaps += static_cast<double>(s) > kFrameGapFactor * static_cast<double>(period) ? 1 : 0;
  const double imu_dt = Median(acc.imu_dt_s);
  if (imu_dt > 0.0) r.imu_rate_hz = 1.0 / imu_dt;
  for (double dt : acc.imu_dt_s) {
    if (dt > kImuGapFactor * imu_dt) ++r.imu_gaps;
    r.imu_longest_gap_s = std::max(r.imu_longest_gap_s, dt);
  }
  if (acc.accel_count > 0) r.accel_mean_first_s = acc.accel_sum / static_cast<double>(acc.accel_count);
}

void AddWarnings(InspectReport& r) {
  std::vector<std::string>& w = r.warnings;
  w.insert(w.end(), r.info.warnings.begin(), r.info.warnings.end());
  if (r.frames == 0 && r.stopped.empty()) w.push_back("no LiDAR frame: there is nothing to map");
  if (!r.info.has_point_time) w.push_back("no per-point time: deskew will be approximate");
  if (r.info.point_time_note.rfind("synthesized", 0) == 0)
    w.push_back("per-point time is synthesized from azimuth, not measured");
  if (r.frames_with_point_time > 0 && (r.sweep_max_s > kLongSweepS || r.sweep_max_s < kShortSweepS)) {
    w.push_back(
        fmt::format("per-point time spans {:.4g} .. {:.4g} s per sweep, unusual for a spinning LiDAR: check "
                    "its unit (--point-time-unit) and origin",
                    r.sweep_min_s, r.sweep_max_s));
  }
  if (!r.info.has_imu) w.push_back("no IMU: LiDAR-only mode (constant-velocity motion model)");
  const double imu_dt = r.imu_rate_hz > 0.0 ? 1.0 / r.imu_rate_hz : 0.0;
  if (r.imu_samples > 0 && r.imu_longest_gap_s > std::max(kBigImuGapS, kBigImuGapFactor * imu_dt)) {
    w.push_back(fmt::format("big IMU gaps: {} gaps, the longest {:.3f} s (median spacing {:.4f} s)",
                            r.imu_gaps, r.imu_longest_gap_s, imu_dt));
  }
  if (r.frames_without_imu > 0) w.push_back(fmt::format("{} frames got no IMU sample", r.frames_without_imu));
  if (r.non_finite_points > 0) {
    w.push_back(fmt::format("{} NaN/inf points in {} frames", r.non_finite_points, r.frames_with_non_finite));
  }
  if (r.info.has_ground_truth && r.frames_with_ground_truth < r.frames) {
    w.push_back(fmt::format("ground truth covers {} of {} frames", r.frames_with_ground_truth, r.frames));
  }
  if (r.frame_gaps > 0) w.push_back(fmt::format("{} gaps between sweeps (missing frames)", r.frame_gaps));
  if (!r.stopped.empty())
    w.push_back(fmt::format("reading stopped after {} frames: {}", r.frames, r.stopped));
}

}  // namespace

InspectReport InspectSequence(SequenceSource& source, const std::function<void(std::size_t)>& on_frame) {
  InspectReport report;
  report.info = source.Info();
  Accumulator acc;
  try {
    while (std::optional<Frame> frame = source.Next()) {
      AddFrame(*frame, acc, report);
      if (on_frame) on_frame(report.frames);
    }
  } catch (const InputError& e) {
    report.stopped = e.what();
  }
  report.info.warnings = source.Info().warnings;  // loaders add some while streaming
  Summarise(acc, report);
  AddWarnings(report);
  return report;
}

}  // namespace pgff::loaders

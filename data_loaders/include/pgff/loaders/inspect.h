// What a loader delivers, before any processing (`pgff inspect`): counts, rates, gaps and the warnings a
// user must read before mapping. Reads the whole (selected) sequence once, frame by frame.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

struct InspectReport {
  SequenceInfo info;
  std::size_t frames = 0;
  double duration_s = 0.0;     ///< first sweep start to last sweep end
  double scan_rate_hz = 0.0;   ///< 1 / median spacing of the sweep starts
  std::size_t frame_gaps = 0;  ///< spacings above 1.5 x the median (missing sweeps)
  std::size_t points_min = 0, points_median = 0, points_max = 0, points_total = 0;
  std::size_t non_finite_points = 0;  ///< NaN or inf coordinates
  std::size_t frames_with_non_finite = 0;
  std::size_t frames_with_point_time = 0;
  double sweep_min_s = 0.0, sweep_max_s = 0.0;  ///< Scan::duration_s range
  std::size_t imu_samples = 0;
  double imu_rate_hz = 0.0;  ///< 1 / median IMU spacing
  std::size_t imu_gaps = 0;  ///< IMU spacings above 2 x the median (at least one sample missing)
  double imu_longest_gap_s = 0.0;
  std::size_t frames_without_imu = 0;                 ///< frames after the first that got no IMU sample
  std::optional<Eigen::Vector3d> accel_mean_first_s;  ///< mean IMU acceleration over the first second
  std::size_t frames_with_ground_truth = 0;
  double ground_truth_path_m = 0.0;
  std::vector<std::string> warnings;
  std::string stopped;  ///< the error that ended the reading early (frames before are counted)
};

/// Reads every frame of `source`, calling on_frame(frames done) after each. A bad record (InputError)
/// ends the reading; the report then holds what came before and the error in `stopped`.
InspectReport InspectSequence(SequenceSource& source, const std::function<void(std::size_t)>& on_frame = {});

/// Human-readable report, one "key: value" per line, warnings last.
std::string FormatInspectText(const InspectReport& report);
nlohmann::json InspectToJson(const InspectReport& report);

}  // namespace pgff::loaders

// What the tables need from one results folder of a bench run (OUT/runs/<sequence>/<method>/run<r>/):
// the marker bench_run.json (written last: status and, for a failure, the reason), run.json (accuracy of
// the odometry and of the final trajectory, loop-closure summary), eval.json (loop TP/FP/FN of `pgff eval
// run`, loop runs only) and frames.csv (per-frame timing, iterations, conditioning).
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgff/results/layout.h"

namespace pgff::experiments {

/// Written last into a run folder; a folder without it is not complete and is run again.
inline constexpr const char* kRunMarker = results::kBenchRunJson;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Per-frame values of frames.csv, frames with an IEKF update only (iterations > 0).
struct FrameSeries {
  std::vector<double> ms_imu, ms_preprocess, ms_weights, ms_update, ms_map, ms_total;
  std::vector<double> iterations, condition_number;
};

struct LoopCounts {
  bool present = false;  ///< eval.json was found
  double committed = 0, true_positives = 0, false_positives = 0, events = 0, events_found = 0;
};

struct RunRecord {
  enum class Status { kMissing, kOk, kFailed };
  Status status = Status::kMissing;
  std::string failure;  ///< kFailed: why

  // Odometry (metrics_odometry of run.json: the filter's poses, before loop closure).
  double ate_m = kNaN;                      ///< ATE rmse after SE(3) alignment
  double rpe_translation_percent = kNaN;    ///< mean RPE translation over rpe_delta_m, % of it
  double rpe_rotation_deg_per_100m = kNaN;  ///< mean RPE rotation over rpe_delta_m, per 100 m
  double rpe_delta_m = kNaN;
  double nees = kNaN;        ///< mean 6-DoF pose NEES of the filter covariance P (map-relative)
  double nees_world = kNaN;  ///< the same against P + the map's drift (eval/drift_covariance.h)
  double path_length_m = kNaN;
  double ate_final_m = kNaN;  ///< metrics of run.json: after loop closure
  double rpe_translation_final_percent = kNaN, rpe_rotation_final_deg_per_100m = kNaN;

  // Loop closure (run.json "loop" and eval.json).
  LoopCounts loops;
  double mean_active_hypotheses = kNaN, mean_seconds_to_commit = kNaN;
  double hypothesis_ms_per_frame = kNaN;  ///< the hypotheses' evidence per frame (the paper's 0.53 ms)
  /// Everything loop closure costs, spread over the frames: evidence, keyframe descriptors and
  /// registration, pose graph.
  double loop_ms_per_frame = kNaN;

  FrameSeries frames;
  double wall_time_s = kNaN;
  std::size_t num_frames = 0;
  /// FNV-1a of odometry_tum.txt and trajectory_tum.txt: equal digests = identical trajectories.
  std::uint64_t trajectory_digest = 0;
};

/// Reads a run folder through the results reader (results/folder.h). Never throws for a broken folder:
/// the record is then kFailed with the reason.
RunRecord LoadRunRecord(const std::filesystem::path& run_dir);

/// FNV-1a 64-bit hash of a file's bytes, continuing from `hash` (0 if the file cannot be read).
std::uint64_t HashFile(const std::filesystem::path& path, std::uint64_t hash = 14695981039346656037ull);

}  // namespace pgff::experiments

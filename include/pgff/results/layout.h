// The results folder of `pgff run` (DESIGN.md section 5): every file name in one place, so that the
// writers (results_writer.h), the one reader (folder.h) and the tools around them (bench, report, eval)
// cannot drift apart.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace pgff::results {

/// Written into run.json as "results_format_version". It covers the names below, the columns and number
/// formats of the CSV files (frames.csv, loops.csv, loop_edges.csv, odometry_covariance.csv), the
/// trajectory formats (TUM, KITTI), the map.ply / snapshot layout (binary little-endian, float x y z then
/// one float per attribute) and the keys of run.json that readers rely on (input.path, method, counts,
/// metrics, metrics_odometry, loop, status, stopped). Raise it when any of these changes in a way an old
/// reader would misread.
inline constexpr int kFormatVersion = 1;
inline constexpr const char* kFormatVersionKey = "results_format_version";

inline constexpr const char* kTrajectoryTum = "trajectory_tum.txt";      ///< final poses, TUM
inline constexpr const char* kTrajectoryKitti = "trajectory_kitti.txt";  ///< final poses, KITTI
inline constexpr const char* kOdometryTum = "odometry_tum.txt";          ///< poses before loop closure
inline constexpr const char* kFramesCsv = "frames.csv";                  ///< streamed, one row per frame
inline constexpr const char* kLoopsCsv = "loops.csv";                    ///< every loop candidate
inline constexpr const char* kLoopEdgesCsv = "loop_edges.csv";           ///< committed loop edges
inline constexpr const char* kOdometryCovarianceCsv = "odometry_covariance.csv";
inline constexpr const char* kRunJson = "run.json";    ///< manifest
inline constexpr const char* kEvalJson = "eval.json";  ///< `pgff eval run`
inline constexpr const char* kMapPly = "map.ply";      ///< global map
inline constexpr const char* kConfigResolved = "config_resolved.yaml";
inline constexpr const char* kSnapshotsDir = "snapshots";  ///< snapshots/frame_NNNNNN.ply
inline constexpr const char* kReportDir = "report";        ///< `pgff report`
inline constexpr const char* kReportHtml = "report.html";  ///< report/report.html
/// Written last into a run folder of `pgff bench`; a folder without it is not complete.
inline constexpr const char* kBenchRunJson = "bench_run.json";

/// Ground truth a user may put into the folder (the reader looks for these, in this order).
inline constexpr const char* kGroundTruthTum = "ground_truth_tum.txt";
inline constexpr const char* kGtTum = "gt_tum.txt";
/// The simulator's sequence folder (an input, not a results file): its ground truth and true revisits.
inline constexpr const char* kSimGroundTruthTum = "gt_scan_end_tum.txt";
inline constexpr const char* kSimLoopsGtCsv = "loops_gt.csv";

/// "frame_000100.ply": the snapshot of frame `index` inside kSnapshotsDir.
std::string SnapshotFileName(std::size_t index);

/// Every file and folder a run and its readers write into a results folder (run.json first: clearing it
/// first leaves a folder that says it is incomplete at every step of the clearing).
std::vector<std::string> RunOutputNames();

/// True for a name this folder's atomic writers leave behind when killed ("<name>.tmp-<pid>").
bool IsTemporaryOutputName(const std::string& file_name);

}  // namespace pgff::results

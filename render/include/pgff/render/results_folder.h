// What the figures read from a results folder of `pgff run` (DESIGN.md section 5). Every file is optional
// here; each figure says which ones it needs (figures.h).
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pgff/common/trajectory.h"

namespace pgff::render {

/// frames.csv as numeric columns (empty cells are NaN); the text column `note` is kept as text.
struct FramesTable {
  std::vector<std::string> columns;
  std::map<std::string, std::vector<double>> values;
  std::vector<std::string> notes;
  std::size_t rows = 0;

  bool Has(const std::string& column) const { return values.count(column) > 0; }
  /// The column, or all-NaN when absent.
  std::vector<double> Column(const std::string& column) const;
  /// True when the column exists and has at least one finite value.
  bool HasValues(const std::string& column) const;
};

/// One row of loops.csv.
struct LoopRecord {
  long id = -1;
  long query_frame = -1, match_frame = -1;
  long created_frame = -1, resolved_frame = -1;
  double descriptor_score = 0, yaw_guess_deg = 0, fitness = 0, rmse_m = 0;
  std::string status, reason;
  std::vector<std::pair<long, double>> posterior_history;  ///< (frame, posterior)
};

struct ResultsFolder {
  std::filesystem::path dir;
  std::string name;  ///< a short label: run.json "method" and the folder name
  nlohmann::json run = nlohmann::json::object();
  std::optional<FramesTable> frames;
  Trajectory trajectory;  ///< trajectory_tum.txt (final)
  Trajectory odometry;    ///< odometry_tum.txt (before loop closure)
  std::optional<Trajectory> ground_truth;
  std::filesystem::path ground_truth_path;
  std::optional<std::vector<LoopRecord>> loops;
  std::filesystem::path map_ply;                 ///< empty when absent
  std::vector<std::filesystem::path> snapshots;  ///< snapshots/frame_NNNNNN.ply, sorted
  std::vector<std::string> warnings;             ///< files present but unreadable, said in words

  /// Position of frame `index` (frames.csv stamp -> nearest trajectory pose within 50 ms).
  std::optional<Eigen::Vector3d> FramePosition(long index) const;
  /// "key: value" of config_resolved.yaml under the top-level `section`, if present.
  std::optional<double> ConfigNumber(const std::string& section, const std::string& key) const;

  std::map<std::string, std::map<std::string, std::string>> config;  ///< section -> key -> value text
};

/// Reads what exists. Ground truth: `gt_override` if given, else a path named in run.json
/// ("ground_truth", "gt", "input.ground_truth"), else ground_truth_tum.txt / gt_tum.txt in the folder, else
/// gt_scan_end_tum.txt of the simulator input (run.json input.path). TUM or KITTI (by field count).
/// Throws pgff::InputError when `dir` is not a folder or holds none of the results files.
ResultsFolder LoadResultsFolder(const std::filesystem::path& dir,
                                const std::optional<std::filesystem::path>& gt_override = std::nullopt);

/// Reads loops.csv (columns by header name). Throws pgff::InputError naming the line.
std::vector<LoopRecord> ReadLoopsCsv(const std::filesystem::path& path);
/// Reads frames.csv. Throws pgff::InputError naming the line.
FramesTable ReadFramesCsv(const std::filesystem::path& path);

}  // namespace pgff::render

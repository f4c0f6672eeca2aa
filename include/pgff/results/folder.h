// The one reader of a results folder of `pgff run` (DESIGN.md section 5; names in layout.h). The figures
// and the report load everything that exists at once (LoadResultsFolder: every file optional, each figure
// says which ones it needs); `pgff eval run` and the bench tables read only the files they need, through
// the functions below, so that a file they do not use cannot fail them.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/time.h"
#include "pgff/common/trajectory.h"
#include "pgff/eval/nees.h"
#include "pgff/results/loops_csv.h"

namespace pgff::results {

/// frames.csv as numeric columns (empty or non-numeric cells are NaN); the text column `note` is kept as
/// text.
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

/// config_resolved.yaml's scalars: section -> key -> value text (top-level scalars under section "").
using ConfigScalars = std::map<std::string, std::map<std::string, std::string>>;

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
  ConfigScalars config;

  /// Position of frame `index` (frames.csv stamp -> nearest trajectory pose within 50 ms).
  std::optional<Eigen::Vector3d> FramePosition(long index) const;
  /// "key: value" of config_resolved.yaml under the top-level `section`, if present.
  std::optional<double> ConfigNumber(const std::string& section, const std::string& key) const;
};

/// The run.json of a results folder, checked before anything else is read: InputError when it is
/// missing (the run was killed, is still running, or this is no results folder) or not JSON. `warning`
/// (when given) is set to a sentence when its status is not "complete" (stopped, interrupted), else "".
nlohmann::json RequireRunJson(const std::filesystem::path& dir, std::string* warning = nullptr);

/// Reads what exists (run.json must: RequireRunJson; a status other than complete is in warnings).
/// Ground truth: `gt_override` if given, else FindGroundTruth. TUM or KITTI (by field
/// count). Throws InputError when `dir` is not a folder or holds none of the results files, or when a
/// file that is there cannot be read (naming the file and line).
ResultsFolder LoadResultsFolder(const std::filesystem::path& dir,
                                const std::optional<std::filesystem::path>& gt_override = std::nullopt);

/// A path named in run.json ("ground_truth", "gt", "input.ground_truth", "input.gt"; relative to the
/// folder), else ground_truth_tum.txt / gt_tum.txt in the folder, else gt_scan_end_tum.txt of the
/// simulator input (run.json input.path): the first that is a file.
std::optional<std::filesystem::path> FindGroundTruth(const std::filesystem::path& dir,
                                                     const nlohmann::json& run);

/// Reads frames.csv. Throws InputError naming the line of a row with too few fields.
FramesTable ReadFramesCsv(const std::filesystem::path& path);
/// frames.csv of the folder: scan end stamp per frame index (exact integers; -1 for an index without a
/// row). Throws InputError when the folder has no frames.csv (not a results folder) or a field is not an
/// integer.
std::vector<TimeNs> ReadFrameStamps(const std::filesystem::path& dir);
/// The scalars of a YAML file written by pgff (config_resolved.yaml); an unreadable file gives none.
ConfigScalars ReadConfigScalars(const std::filesystem::path& path);
/// A JSON file (run.json, eval.json, bench_run.json): null when it is absent or not JSON; then `error`
/// (when given) says why ("" when absent).
nlohmann::json ReadJsonFile(const std::filesystem::path& path, std::string* error = nullptr);

/// The odometry of a folder with its filter covariances (odometry_covariance.csv, index-aligned with
/// odometry_tum.txt); covariances is empty for folders written before the file existed.
struct OdometryWithCovariance {
  Trajectory poses;
  std::vector<eval::PoseCovariance6> covariances;
};
/// trajectory_tum.txt of the folder (the final poses). Throws InputError naming the file and line.
Trajectory ReadFinalTrajectory(const std::filesystem::path& dir);
/// Throws InputError naming the file when odometry_tum.txt is missing or broken, or when the
/// covariances' stamps are not the poses'.
OdometryWithCovariance ReadOdometryWithCovariance(const std::filesystem::path& dir);

}  // namespace pgff::results

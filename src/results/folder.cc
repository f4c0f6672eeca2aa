#include "pgff/results/folder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "pgff/common/csv.h"
#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/results/layout.h"
#include "pgff/results/pose_covariance_csv.h"
#include "text_fields.h"

namespace pgff::results {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool IsFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::vector<fs::path> Snapshots(const fs::path& dir) {
  std::vector<fs::path> snapshots;
  std::error_code ec;
  if (!fs::is_directory(dir / kSnapshotsDir, ec)) return snapshots;
  for (const auto& entry : fs::directory_iterator(dir / kSnapshotsDir)) {
    if (entry.path().extension() == ".ply") snapshots.push_back(entry.path());
  }
  std::sort(snapshots.begin(), snapshots.end());
  return snapshots;
}

std::string Label(const fs::path& dir, const nlohmann::json& run) {
  std::string label = fs::absolute(dir).lexically_normal().filename().string();
  if (label.empty() || label == "results")
    label = fs::absolute(dir).lexically_normal().parent_path().filename().string() + "/" + label;
  const std::string method = run.value("method", std::string());
  return method.empty() ? label : fmt::format("{} ({})", method, label);
}

}  // namespace

std::vector<double> FramesTable::Column(const std::string& column) const {
  auto it = values.find(column);
  return it == values.end() ? std::vector<double>(rows, kNaN) : it->second;
}

bool FramesTable::HasValues(const std::string& column) const {
  auto it = values.find(column);
  if (it == values.end()) return false;
  return std::any_of(it->second.begin(), it->second.end(), [](double v) { return std::isfinite(v); });
}

FramesTable ReadFramesCsv(const fs::path& path) {
  const CsvTable csv = ReadCsvTable(path);
  FramesTable table;
  table.columns = csv.header;
  for (const std::string& c : table.columns) {
    if (c != "note") table.values[c];
  }
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const std::vector<std::string>& fields = csv.rows[k];
    if (fields.size() + 1 < table.columns.size()) {  // the last column (note) may be left off
      throw InputError(fmt::format("{}:{}: {} fields, expected {} (header)", path.string(),
                                   csv.line_numbers[k], fields.size(), table.columns.size()));
    }
    for (std::size_t i = 0; i < table.columns.size(); ++i) {
      const std::string& cell = csv.Field(k, static_cast<int>(i));
      if (table.columns[i] == "note") {
        table.notes.push_back(cell);
      } else {
        table.values[table.columns[i]].push_back(ParseNumber(cell));
      }
    }
    ++table.rows;
  }
  return table;
}

std::vector<TimeNs> ReadFrameStamps(const fs::path& dir) {
  const fs::path path = dir / kFramesCsv;
  if (!IsFile(path))
    throw InputError(fmt::format("{}: not a results folder of `pgff run` (no {})", dir.string(), kFramesCsv));
  std::vector<TimeNs> stamps;
  const CsvTable csv = ReadCsvTable(path);
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const auto index = static_cast<std::size_t>(csv.Integer(k, 0));
    if (stamps.size() <= index) stamps.resize(index + 1, -1);
    stamps[index] = csv.Integer(k, 1);
  }
  return stamps;
}

ConfigScalars ReadConfigScalars(const fs::path& path) {
  ConfigScalars config;
  std::ifstream in(path);
  std::string line, section;
  while (std::getline(in, line)) {
    const auto hash = line.find(" #");
    if (hash != std::string::npos) line.resize(hash);
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const bool top = line[0] != ' ';
    std::string key = line.substr(0, colon);
    key.erase(0, key.find_first_not_of(' '));
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    while (!value.empty() && (value.back() == ' ' || value.back() == '\r')) value.pop_back();
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
      value = value.substr(1, value.size() - 2);
    if (top) {
      section = key;
      if (!value.empty()) config[""][key] = value;
    } else {
      config[section][key] = value;
    }
  }
  return config;
}

nlohmann::json ReadJsonFile(const fs::path& path, std::string* error) {
  if (error != nullptr) error->clear();
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    if (error != nullptr) *error = e.what();
    return nullptr;
  }
}

std::optional<fs::path> FindGroundTruth(const fs::path& dir, const nlohmann::json& run) {
  auto from_json = [&run](std::initializer_list<const char*> keys) -> std::optional<fs::path> {
    const nlohmann::json* node = &run;
    for (const char* k : keys) {
      if (!node->is_object() || !node->contains(k)) return std::nullopt;
      node = &(*node)[k];
    }
    if (node->is_string()) return fs::path(node->get<std::string>());
    if (node->is_object() && node->contains("path") && (*node)["path"].is_string()) {
      return fs::path((*node)["path"].get<std::string>());
    }
    return std::nullopt;
  };
  std::vector<fs::path> candidates;
  for (auto keys : {std::initializer_list<const char*>{"ground_truth"},
                    {"gt"},
                    {"input", "ground_truth"},
                    {"input", "gt"}}) {
    if (auto p = from_json(keys)) candidates.push_back(p->is_relative() ? dir / *p : *p);
  }
  candidates.push_back(dir / kGroundTruthTum);
  candidates.push_back(dir / kGtTum);
  if (auto input = from_json({"input", "path"})) candidates.push_back(*input / kSimGroundTruthTum);
  for (const fs::path& p : candidates) {
    if (IsFile(p)) return p;
  }
  return std::nullopt;
}

Trajectory ReadFinalTrajectory(const fs::path& dir) {
  return pgff::ReadTum(dir / kTrajectoryTum);
}

OdometryWithCovariance ReadOdometryWithCovariance(const fs::path& dir) {
  OdometryWithCovariance o;
  o.poses = pgff::ReadTum(dir / kOdometryTum);
  const fs::path path = dir / kOdometryCovarianceCsv;
  if (!IsFile(path)) return o;
  StampedPoseCovariances c = ReadPoseCovariancesCsv(path);
  if (c.stamps_ns != o.poses.stamps_ns) {
    throw InputError(fmt::format("{}: {} rows whose stamps are not those of the {} poses of {}",
                                 path.string(), c.stamps_ns.size(), o.poses.Size(), kOdometryTum));
  }
  o.covariances = std::move(c.covariances);
  return o;
}

std::optional<Eigen::Vector3d> ResultsFolder::FramePosition(long index) const {
  if (!frames || trajectory.Empty() || !trajectory.HasStamps() || index < 0) return std::nullopt;
  const std::vector<double>& idx = frames->values.at("index");
  const auto& stamps = frames->values.count("stamp_ns") ? frames->values.at("stamp_ns") : idx;
  auto row = static_cast<std::size_t>(index);
  if (row >= idx.size() || static_cast<long>(idx[row]) != index) {
    auto it = std::find(idx.begin(), idx.end(), static_cast<double>(index));
    if (it == idx.end()) return std::nullopt;
    row = static_cast<std::size_t>(it - idx.begin());
  }
  const auto stamp = static_cast<TimeNs>(stamps[row]);
  const auto& s = trajectory.stamps_ns;
  auto it = std::lower_bound(s.begin(), s.end(), stamp);
  std::size_t best = it == s.end() ? s.size() - 1 : static_cast<std::size_t>(it - s.begin());
  if (best > 0 && (it == s.end() || std::llabs(s[best - 1] - stamp) < std::llabs(s[best] - stamp))) --best;
  if (std::llabs(s[best] - stamp) > 50'000'000) return std::nullopt;
  return trajectory.Position(best);
}

std::optional<double> ResultsFolder::ConfigNumber(const std::string& section, const std::string& key) const {
  auto s = config.find(section);
  if (s == config.end()) return std::nullopt;
  auto k = s->second.find(key);
  if (k == s->second.end()) return std::nullopt;
  const double v = ParseNumber(k->second);
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

nlohmann::json RequireRunJson(const fs::path& dir, std::string* warning) {
  const fs::path path = dir / kRunJson;
  if (!IsFile(path)) {
    throw InputError(
        fmt::format("{}: missing: the run did not finish (killed, or still running) or {} is "
                    "not a results folder; its files are not one run's results",
                    path.string(), dir.string()));
  }
  std::string error;
  nlohmann::json run = ReadJsonFile(path, &error);
  if (!error.empty() || !run.is_object()) {
    throw InputError(fmt::format("{}: not a JSON object ({})", path.string(), error.empty() ? "?" : error));
  }
  const std::string status =
      run.contains("status") && run["status"].is_string() ? run["status"].get<std::string>() : "";
  if (warning != nullptr) {
    *warning =
        status == "complete" || status.empty()  // folders written before the status existed
            ? std::string()
            : fmt::format(
                  "{}: status \"{}\": the results cover only the frames before the run "
                  "stopped{}",
                  path.string(), status,
                  run.contains("stopped") ? " (" + run["stopped"].value("error", std::string()) + ")" : "");
  }
  return run;
}

ResultsFolder LoadResultsFolder(const fs::path& dir, const std::optional<fs::path>& gt_override) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: not a results folder (no such directory)", dir.string()));
  ResultsFolder f;
  f.dir = dir;
  const auto has = [&dir](const char* name) { return IsFile(dir / name); };
  std::string status_warning;
  f.run = RequireRunJson(dir, &status_warning);
  if (!status_warning.empty()) f.warnings.push_back(status_warning);
  if (has(kFramesCsv)) f.frames = ReadFramesCsv(dir / kFramesCsv);
  if (has(kTrajectoryTum)) f.trajectory = pgff::ReadTum(dir / kTrajectoryTum);
  if (has(kOdometryTum)) f.odometry = pgff::ReadTum(dir / kOdometryTum);
  if (has(kLoopsCsv)) f.loops = ReadLoopsCsv(dir / kLoopsCsv);
  if (has(kMapPly)) f.map_ply = dir / kMapPly;
  if (has(kConfigResolved)) f.config = ReadConfigScalars(dir / kConfigResolved);
  f.snapshots = Snapshots(dir);
  if (!f.frames && f.trajectory.Empty() && !f.loops && f.map_ply.empty() && f.snapshots.empty()) {
    throw InputError(fmt::format("{}: not a results folder (none of {}, {}, {}, {}, {}/)", dir.string(),
                                 kFramesCsv, kTrajectoryTum, kLoopsCsv, kMapPly, kSnapshotsDir));
  }
  const std::optional<fs::path> gt = gt_override ? gt_override : FindGroundTruth(dir, f.run);
  if (gt) {
    if (gt_override && !fs::is_regular_file(*gt, ec))
      throw InputError(fmt::format("{}: ground truth file not found", gt->string()));
    f.ground_truth = pgff::ReadTrajectory(*gt, pgff::GuessFormat(*gt));
    f.ground_truth_path = *gt;
  }
  f.name = Label(dir, f.run);
  return f;
}

}  // namespace pgff::results

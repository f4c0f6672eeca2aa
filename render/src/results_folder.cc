#include "pgff/render/results_folder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "pgff/common/csv.h"
#include "pgff/common/error.h"
#include "pgff/eval/trajectory_io.h"

namespace pgff::render {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ParseNumber(const std::string& s) {
  if (s.empty()) return kNaN;
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? v : kNaN;
  } catch (const std::exception&) {
    return kNaN;
  }
}

long ParseLong(const std::string& s) {
  const double v = ParseNumber(s);
  return std::isfinite(v) ? static_cast<long>(v) : -1;
}

std::map<std::string, std::map<std::string, std::string>> ReadConfigScalars(const fs::path& path) {
  std::map<std::string, std::map<std::string, std::string>> config;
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
  candidates.push_back(dir / "ground_truth_tum.txt");
  candidates.push_back(dir / "gt_tum.txt");
  if (auto input = from_json({"input", "path"})) candidates.push_back(*input / "gt_scan_end_tum.txt");
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
  }
  return std::nullopt;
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

std::vector<LoopRecord> ReadLoopsCsv(const fs::path& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0) return {};
  const CsvTable csv = ReadCsvTable(path);
  const auto col = [&csv](const char* name) { return csv.Column(name); };
  const int c_id = col("id"), c_q = col("query_frame"), c_m = col("match_frame"),
            c_created = col("created_frame"), c_score = col("descriptor_score"), c_yaw = col("yaw_guess_deg"),
            c_fit = col("fitness"), c_rmse = col("rmse_m"), c_status = col("status"),
            c_reason = col("reason"), c_resolved = col("resolved_frame"),
            c_history = col("posterior_history");
  if (c_q < 0 || c_m < 0 || c_status < 0) {
    throw InputError(
        fmt::format("{}:1: expected columns query_frame, match_frame and status", path.string()));
  }
  std::vector<LoopRecord> loops;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const int line_no = csv.line_numbers[k];
    auto get = [&csv, k](int c) { return csv.Field(k, c); };
    LoopRecord r;
    r.id = c_id >= 0 ? ParseLong(get(c_id)) : static_cast<long>(loops.size());
    r.query_frame = ParseLong(get(c_q));
    r.match_frame = ParseLong(get(c_m));
    r.created_frame = ParseLong(get(c_created));
    r.resolved_frame = ParseLong(get(c_resolved));
    r.descriptor_score = ParseNumber(get(c_score));
    r.yaw_guess_deg = ParseNumber(get(c_yaw));
    r.fitness = ParseNumber(get(c_fit));
    r.rmse_m = ParseNumber(get(c_rmse));
    r.status = get(c_status);
    r.reason = get(c_reason);
    std::stringstream history(get(c_history));
    std::string pair;
    while (std::getline(history, pair, ';')) {
      const auto colon = pair.find(':');
      if (colon == std::string::npos) continue;
      const long frame = ParseLong(pair.substr(0, colon));
      const double posterior = ParseNumber(pair.substr(colon + 1));
      if (frame >= 0 && std::isfinite(posterior)) r.posterior_history.emplace_back(frame, posterior);
    }
    if (r.query_frame < 0 || r.match_frame < 0) {
      throw InputError(
          fmt::format("{}:{}: query_frame and match_frame must be frame indices", path.string(), line_no));
    }
    loops.push_back(std::move(r));
  }
  return loops;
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

ResultsFolder LoadResultsFolder(const fs::path& dir, const std::optional<fs::path>& gt_override) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: not a results folder (no such directory)", dir.string()));
  ResultsFolder f;
  f.dir = dir;
  auto has = [&dir](const char* name) {
    std::error_code e;
    return fs::is_regular_file(dir / name, e);
  };
  if (has("run.json")) {
    std::ifstream in(dir / "run.json");
    try {
      f.run = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      f.warnings.push_back(fmt::format("run.json is not valid JSON ({})", e.what()));
    }
  }
  if (has("frames.csv")) f.frames = ReadFramesCsv(dir / "frames.csv");
  if (has("trajectory_tum.txt")) f.trajectory = eval::ReadTum(dir / "trajectory_tum.txt");
  if (has("odometry_tum.txt")) f.odometry = eval::ReadTum(dir / "odometry_tum.txt");
  if (has("loops.csv")) f.loops = ReadLoopsCsv(dir / "loops.csv");
  if (has("map.ply")) f.map_ply = dir / "map.ply";
  if (has("config_resolved.yaml")) f.config = ReadConfigScalars(dir / "config_resolved.yaml");
  if (fs::is_directory(dir / "snapshots", ec)) {
    for (const auto& entry : fs::directory_iterator(dir / "snapshots")) {
      if (entry.path().extension() == ".ply") f.snapshots.push_back(entry.path());
    }
    std::sort(f.snapshots.begin(), f.snapshots.end());
  }
  if (!f.frames && f.trajectory.Empty() && !f.loops && f.map_ply.empty() && f.snapshots.empty()) {
    throw InputError(
        fmt::format("{}: not a results folder (none of frames.csv, trajectory_tum.txt, loops.csv, "
                    "map.ply, snapshots/)",
                    dir.string()));
  }
  const std::optional<fs::path> gt = gt_override ? gt_override : FindGroundTruth(dir, f.run);
  if (gt) {
    if (gt_override && !fs::is_regular_file(*gt, ec)) {
      throw InputError(fmt::format("{}: ground truth file not found", gt->string()));
    }
    f.ground_truth = eval::ReadTrajectory(*gt, eval::GuessFormat(*gt));
    f.ground_truth_path = *gt;
  }
  std::string label = fs::absolute(dir).lexically_normal().filename().string();
  if (label.empty() || label == "results")
    label = fs::absolute(dir).lexically_normal().parent_path().filename().string() + "/" + label;
  const std::string method = f.run.value("method", std::string());
  f.name = method.empty() ? label : fmt::format("{} ({})", method, label);
  return f;
}

}  // namespace pgff::render

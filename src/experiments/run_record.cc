#include "pgff/experiments/run_record.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pgff/common/csv.h"

namespace pgff::experiments {

namespace fs = std::filesystem;

namespace {

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// A number at a JSON path ("a/b/c"), NaN when absent or not a number (nlohmann writes NaN as null).
double At(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* node = &j;
  std::stringstream ss(path);
  std::string key;
  while (std::getline(ss, key, '/')) {
    if (!node->is_object() || !node->contains(key)) return kNaN;
    node = &(*node)[key];
  }
  return node->is_number() ? node->get<double>() : kNaN;
}

double ToDouble(const std::string& s) {
  if (s.empty()) return kNaN;
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    return kNaN;
  }
}

// frames.csv by column name; frames without an IEKF update (initialisation) are left out. A missing or
// empty file gives no frames (the run record says why elsewhere); a field that is not a number is NaN.
FrameSeries ReadFrames(const fs::path& path, std::size_t* num_frames) {
  FrameSeries f;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) == 0) return f;
  const CsvTable csv = ReadCsvTable(path);
  *num_frames += csv.rows.size();
  const auto column = [&csv](const char* name) { return csv.Column(name); };
  const int c_iterations = column("iterations"), c_condition = column("condition_number"),
            c_imu = column("ms_imu"), c_preprocess = column("ms_preprocess"), c_weights = column("ms_weights"),
            c_update = column("ms_update"), c_map = column("ms_map"), c_total = column("ms_total");
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const auto get = [&](int c) { return ToDouble(csv.Field(k, c)); };
    const double iterations = get(c_iterations);
    if (!(iterations > 0)) continue;
    f.iterations.push_back(iterations);
    f.condition_number.push_back(get(c_condition));
    f.ms_imu.push_back(get(c_imu));
    f.ms_preprocess.push_back(get(c_preprocess));
    f.ms_weights.push_back(get(c_weights));
    f.ms_update.push_back(get(c_update));
    f.ms_map.push_back(get(c_map));
    f.ms_total.push_back(get(c_total));
  }
  return f;
}

RunRecord Failed(std::string reason) {
  RunRecord r;
  r.status = RunRecord::Status::kFailed;
  r.failure = std::move(reason);
  return r;
}

}  // namespace

std::uint64_t HashFile(const fs::path& path, std::uint64_t hash) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize k = 0; k < in.gcount(); ++k) {
      hash ^= static_cast<unsigned char>(buffer[k]);
      hash *= 1099511628211ull;
    }
  }
  return hash;
}

RunRecord LoadRunRecord(const fs::path& dir) {
  const nlohmann::json marker = ReadJson(dir / kRunMarker);
  if (!marker.is_object()) return RunRecord{};
  if (marker.value("status", "") != "ok")
    return Failed(marker.value("failure", std::string("unknown failure")));
  const nlohmann::json run = ReadJson(dir / "run.json");
  if (!run.is_object()) return Failed("run.json missing or unreadable");
  const nlohmann::json& odometry =
      run.contains("metrics_odometry") ? run["metrics_odometry"] : nlohmann::json();
  if (!odometry.is_object()) return Failed("run.json has no metrics (no ground truth?)");
  if (odometry.contains("failure")) return Failed(odometry["failure"].get<std::string>());
  RunRecord r;
  r.status = RunRecord::Status::kOk;
  r.ate_m = At(odometry, "ate_se3_m/rmse");
  r.rpe_delta_m = At(odometry, "rpe_delta_m");
  r.rpe_translation_percent = At(odometry, "drift_percent");
  r.rpe_rotation_deg_per_100m = At(odometry, "rpe_rotation_deg/mean") / r.rpe_delta_m * 100.0;
  r.nees = At(odometry, "nees_pose_mean");
  r.nees_world = At(odometry, "nees_world_mean");
  r.path_length_m = At(odometry, "path_length_m");
  r.ate_final_m = At(run, "metrics/ate_se3_m/rmse");
  r.rpe_translation_final_percent = At(run, "metrics/drift_percent");
  r.rpe_rotation_final_deg_per_100m =
      At(run, "metrics/rpe_rotation_deg/mean") / At(run, "metrics/rpe_delta_m") * 100.0;
  r.mean_active_hypotheses = At(run, "loop/mean_active_hypotheses");
  // run.json says 0 s when nothing was committed: that is no time, not an instant commitment.
  if (At(run, "loop/hypotheses/committed") > 0)
    r.mean_seconds_to_commit = At(run, "loop/mean_seconds_to_commit");
  r.hypothesis_ms_per_frame = At(run, "loop/ms_per_frame/on_frame_mean");
  const double frames = At(run, "counts/frames");
  const auto or_zero = [](double v) { return std::isfinite(v) ? v : 0.0; };
  if (std::isfinite(r.hypothesis_ms_per_frame) && frames > 0) {
    r.loop_ms_per_frame = r.hypothesis_ms_per_frame +
                          or_zero(At(run, "loop/ms_per_frame/add_keyframe_mean")) *
                              or_zero(At(run, "loop/keyframes")) / frames +
                          or_zero(At(run, "loop/pose_graph_ms_total")) / frames;
  }
  r.wall_time_s = At(run, "wall_time_s");
  const nlohmann::json eval = ReadJson(dir / "eval.json");
  if (eval.is_object() && eval.contains("loops")) {
    r.loops.present = true;
    r.loops.committed = At(eval, "loops/committed");
    r.loops.true_positives = At(eval, "loops/true_positives");
    r.loops.false_positives = At(eval, "loops/false_positives");
    r.loops.events = At(eval, "loops/revisit_events");
    r.loops.events_found = At(eval, "loops/events_found");
  }
  r.frames = ReadFrames(dir / "frames.csv", &r.num_frames);
  r.trajectory_digest = HashFile(dir / "trajectory_tum.txt", HashFile(dir / "odometry_tum.txt"));
  return r;
}

}  // namespace pgff::experiments

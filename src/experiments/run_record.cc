#include "pgff/experiments/run_record.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pgff/common/error.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"

namespace pgff::experiments {

namespace fs = std::filesystem;

namespace {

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

// frames.csv by column name; frames without an IEKF update (initialisation) are left out. A missing or
// empty file gives no frames (the run record says why elsewhere); a field that is not a number is NaN.
FrameSeries ReadFrames(const fs::path& dir, std::size_t* num_frames) {
  FrameSeries f;
  const fs::path path = dir / results::kFramesCsv;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) == 0) return f;
  const results::FramesTable table = results::ReadFramesCsv(path);
  *num_frames += table.rows;
  const std::vector<double> iterations = table.Column("iterations"),
                            condition = table.Column("condition_number"), imu = table.Column("ms_imu"),
                            preprocess = table.Column("ms_preprocess"), weights = table.Column("ms_weights"),
                            update = table.Column("ms_update"), map = table.Column("ms_map"),
                            total = table.Column("ms_total");
  for (std::size_t k = 0; k < table.rows; ++k) {
    if (!(iterations[k] > 0)) continue;
    f.iterations.push_back(iterations[k]);
    f.condition_number.push_back(condition[k]);
    f.ms_imu.push_back(imu[k]);
    f.ms_preprocess.push_back(preprocess[k]);
    f.ms_weights.push_back(weights[k]);
    f.ms_update.push_back(update[k]);
    f.ms_map.push_back(map[k]);
    f.ms_total.push_back(total[k]);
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
  const nlohmann::json marker = results::ReadJsonFile(dir / results::kBenchRunJson);
  if (!marker.is_object()) return RunRecord{};
  if (marker.value("status", "") != "ok")
    return Failed(marker.value("failure", std::string("unknown failure")));
  const nlohmann::json run = results::ReadJsonFile(dir / results::kRunJson);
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
  const nlohmann::json eval = results::ReadJsonFile(dir / results::kEvalJson);
  if (eval.is_object() && eval.contains("loops")) {
    r.loops.present = true;
    r.loops.committed = At(eval, "loops/committed");
    r.loops.true_positives = At(eval, "loops/true_positives");
    r.loops.false_positives = At(eval, "loops/false_positives");
    r.loops.events = At(eval, "loops/revisit_events");
    r.loops.events_found = At(eval, "loops/events_found");
  }
  try {
    r.frames = ReadFrames(dir, &r.num_frames);
  } catch (const InputError& e) {
    return Failed(e.what());
  }
  r.trajectory_digest = HashFile(dir / results::kTrajectoryTum, HashFile(dir / results::kOdometryTum));
  return r;
}

}  // namespace pgff::experiments

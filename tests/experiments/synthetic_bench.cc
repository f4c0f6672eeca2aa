#include "synthetic_bench.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "pgff/experiments/run_record.h"

namespace pgff::test {

namespace fs = std::filesystem;

void WriteSuite(const fs::path& out, const experiments::SuiteSpec& suite) {
  fs::create_directories(out);
  std::ofstream(out / "suite.json") << experiments::ToJson(suite).dump(2);
}

experiments::SequenceSpec FakeSequence(const std::string& name, const std::string& type) {
  experiments::SequenceSpec s;
  s.name = name;
  s.type = type;
  s.world = type == "kitti" ? "open" : type;
  s.purpose = type == "campus" ? "loops" : "odometry";
  return s;
}

void WriteFakeRun(const fs::path& out, const std::string& sequence, const std::string& method, int run,
                  const FakeRun& v) {
  const fs::path dir = out / "runs" / sequence / method / fmt::format("run{}", run);
  fs::create_directories(dir);
  if (!v.failure.empty()) {
    std::ofstream(dir / experiments::kRunMarker)
        << nlohmann::json{{"status", "failed"}, {"failure", v.failure}}.dump();
    return;
  }
  const nlohmann::json odometry = {
      {"ate_se3_m", {{"rmse", v.ate_m}}}, {"drift_percent", v.drift_percent},
      {"rpe_delta_m", v.rpe_delta_m},     {"rpe_rotation_deg", {{"mean", v.rpe_rotation_deg}}},
      {"nees_pose_mean", v.nees},         {"nees_world_mean", v.nees_world},
      {"path_length_m", v.path_length_m}};
  nlohmann::json final_metrics = odometry;
  final_metrics["ate_se3_m"]["rmse"] = v.ate_final_m < 0 ? v.ate_m : v.ate_final_m;
  nlohmann::json run_json = {{"metrics_odometry", odometry},
                             {"metrics", final_metrics},
                             {"wall_time_s", 2.0},
                             {"counts", {{"frames", v.frames.size()}}}};
  if (v.loops) {
    run_json["loop"] = {{"mean_active_hypotheses", v.active_hypotheses},
                        {"mean_seconds_to_commit", v.seconds_to_commit},
                        {"hypotheses", {{"committed", v.tp + v.fp}}},
                        {"keyframes", 10},
                        {"pose_graph_ms_total", 20.0},
                        {"ms_per_frame", {{"on_frame_mean", v.loop_ms}, {"add_keyframe_mean", 4.0}}}};
    std::ofstream(dir / "eval.json") << nlohmann::json{
        {"loops",
         {{"committed", v.tp + v.fp},
          {"true_positives", v.tp},
          {"false_positives", v.fp},
          {"revisit_events", v.events},
          {"events_found", v.found}}}}.dump();
  }
  std::ofstream(dir / "run.json") << run_json.dump(2);
  std::ofstream frames(dir / "frames.csv");
  frames << "index,stamp_ns,iterations,condition_number,ms_imu,ms_preprocess,ms_weights,ms_update,ms_map,ms_"
            "total,note\n";
  for (std::size_t k = 0; k < v.frames.size(); ++k) {
    const FakeFrame& f = v.frames[k];
    frames << fmt::format("{},{},{},{},{},{},{},{},{},{},\n", k, k * 100, f.iterations, f.condition_number,
                          f.ms_imu, f.ms_preprocess, f.ms_weights, f.ms_update, f.ms_map, f.ms_total);
  }
  std::ofstream(dir / "odometry_tum.txt") << v.trajectory;
  std::ofstream(dir / "trajectory_tum.txt") << v.trajectory;
  std::ofstream(dir / experiments::kRunMarker) << nlohmann::json{{"status", "ok"}}.dump();
}

}  // namespace pgff::test

// `pgff run INPUT`: odometry over a recorded or simulated sequence into the results folder (DESIGN.md
// section 5), with the methods uniform (FAST-LIO2-equivalent), gnc, pgff and pgff-gnc, in LiDAR-inertial
// or LiDAR-only mode; then keyframes, deferred loop closure, pose graph and global map (MappingSession).
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>

#include "commands.h"
#include "pgff/app/config.h"
#include "pgff/app/odometry_setup.h"
#include "pgff/app/progress.h"
#include "pgff/app/results_writer.h"
#include "pgff/common/error.h"
#include "pgff/common/version.h"
#include "pgff/eval/pose_covariance_io.h"
#include "pgff/loaders/open_sequence.h"
#include "pgff/mapping/ply_io.h"
#include "pgff/odometry/lio.h"
#include "pgff/pipeline/mapping_session.h"
#include "run_command.h"
#include "run_metrics.h"

namespace pgff::cli {

namespace {

PgffConfig ResolveConfig(const RunOptions& o, const loaders::SequenceInfo& info) {
  PgffConfig config;
  const std::vector<std::string> presets = PresetNames();
  std::string preset = o.preset;
  if (preset.empty() && std::find(presets.begin(), presets.end(), info.lidar_model) != presets.end()) {
    preset = info.lidar_model;  // the source names its sensor
  }
  if (!preset.empty()) ApplyPreset(preset, config);
  if (!o.config_file.empty()) ApplyConfigFile(o.config_file, config);
  if (!o.method.empty()) config.run.method = ParseSpellingOrThrow<OdometryMethod>(o.method, "--method");
  if (!o.mode.empty()) config.run.mode = ParseSpellingOrThrow<RunMode>(o.mode, "--mode");
  if (!o.loop.empty()) config.hypotheses.mode = ParseSpellingOrThrow<LoopMode>(o.loop, "--loop");
  if (o.seed >= 0) config.run.seed = o.seed;
  if (o.threads > 0) config.run.threads = o.threads;
  ValidateOrThrow(config, o.config_file.empty() ? "defaults and flags" : o.config_file);
  return config;
}

MappingSessionParams MakeSessionParams(const PgffConfig& c) {
  MappingSessionParams p;
  p.keyframes = c.keyframes;
  p.pose_graph = c.pose_graph;
  p.global_map = c.global_map;
  p.loop.scan_context = c.scan_context;
  p.loop.verification = c.loop_verification;
  p.loop.hypotheses = c.hypotheses;
  return p;
}

// Frames whose weighted scan is kept as snapshots/frame_NNNNNN.ply (the weights figure, Fig. 3): five
// spread over the sequence when its length is known, else one every 100 frames.
bool IsSnapshotFrame(std::size_t index, std::optional<std::size_t> num_frames) {
  if (!num_frames || *num_frames < 10) return index > 0 && index % 100 == 0;
  for (int k = 1; k <= 5; ++k) {
    if (index == *num_frames * static_cast<std::size_t>(k) / 6) return true;
  }
  return false;
}

// The registration points of a frame in the world frame with their S, C, w (method pgff).
void WriteSnapshot(const std::filesystem::path& dir, const LioFrameOutput& out, const Eigen::Isometry3d& T_imu_lidar) {
  if (out.weights.weight.empty()) return;
  std::filesystem::create_directories(dir);
  AttributedCloud cloud;
  PointAttribute intensity{"intensity", {}}, surprise{"surprise", {}}, consensus{"consensus", {}}, weight{"weight", {}};
  const Eigen::Isometry3f T_world_lidar = (out.state.T_world_imu() * T_imu_lidar).cast<float>();
  const Scan& scan = out.deskewed_scan;
  for (std::size_t k = 0; k < out.registration_indices.size(); ++k) {
    const std::size_t i = out.registration_indices[k];
    cloud.points.push_back(T_world_lidar * scan.points_lidar[i]);
    intensity.values.push_back(scan.intensity.empty() ? 0.f : scan.intensity[i]);
    surprise.values.push_back(out.weights.surprise[k]);
    consensus.values.push_back(out.weights.consensus[k]);
    weight.values.push_back(out.weights.weight[k]);
  }
  cloud.attributes = {intensity, surprise, consensus, weight};
  WritePly((dir / fmt::format("frame_{:06d}.ply", out.diagnostics.index)).string(), cloud);
}

// After the last frame: final optimisation, trajectories (corrected and odometry), loops.csv,
// loop_edges.csv and map.ply. Returns the corrected trajectory; map_stats gets the map's counts.
Trajectory WriteMappingOutputs(MappingSession& session, ResultsWriter& writer, nlohmann::json& map_stats) {
  session.Finish();
  Trajectory estimate = session.CorrectedTrajectory();
  writer.WriteTrajectories(estimate, session.odometry());
  session.WriteLoopsCsv((writer.dir() / "loops.csv").string());
  session.WriteLoopEdgesCsv((writer.dir() / "loop_edges.csv").string());
  const AttributedCloud map_cloud = session.BuildGlobalMap(&map_stats);
  WritePly((writer.dir() / "map.ply").string(), map_cloud);
  return estimate;
}

}  // namespace

nlohmann::json RunCommand(const RunOptions& o, Context& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  const loaders::FrameRange range = loaders::FrameRange::Parse(o.frames);
  // Opened once to learn the sensor (the preset), then with the loader options the config asks for.
  const PgffConfig config = ResolveConfig(o, loaders::OpenSequence(o.input, o.format, range)->Info());
  loaders::LoaderOptions loader_options;
  loader_options.synthesize_point_time = config.preprocess.missing_time == MissingTimePolicy::kAzimuth;
  loader_options.point_time_unit = o.point_time_unit;
  loader_options.kitti_raw_imu_axes = o.kitti_raw_imu;
  auto source = loaders::OpenSequence(o.input, o.format, range, loader_options);
  const loaders::SequenceInfo& info = source->Info();
  const bool lidar_only =
      config.run.mode == RunMode::kLidarOnly || (config.run.mode == RunMode::kAuto && !info.has_imu);
  if (!lidar_only && !info.has_imu) {
    throw InputError(fmt::format("{}: no IMU stream, but --mode lidar-inertial was asked for", o.input));
  }
  for (const std::string& w : info.warnings) fmt::print(stderr, "pgff run: warning: {}\n", w);
  // LiDAR-only: the body is the LiDAR unless the source knows where its IMU sits (the simulator), so that
  // poses stay in the frame of the source's ground truth.
  Eigen::Isometry3d T_imu_lidar = info.extrinsic_known ? info.T_imu_lidar : ConfigExtrinsic(config.sensor);
  if (lidar_only && !info.extrinsic_known) T_imu_lidar = Eigen::Isometry3d::Identity();
  if (!ctx.quiet) {
    fmt::print(stderr, "pgff run: mode {}{}\n", lidar_only ? "lidar-only (constant-velocity motion model)" : "lidar-inertial",
               lidar_only && info.has_imu ? ", the source's IMU is ignored" : "");
  }
  // run.threads bounds every parallel loop of the run (TBB); 0 leaves TBB its default, all cores.
  std::optional<tbb::global_control> thread_limit;
  if (config.run.threads > 0) thread_limit.emplace(tbb::global_control::max_allowed_parallelism, config.run.threads);
  LioParams lio_params = MakeLioParams(config);
  lio_params.lidar_only = lidar_only;
  LioOdometry odometry(lio_params, T_imu_lidar, MakeWeighting(config));
  MappingSession session(MakeSessionParams(config), T_imu_lidar);
  ResultsWriter writer(o.out, config);
  ProgressOptions progress_options;
  progress_options.enabled = !ctx.quiet;
  ProgressReporter progress("run", info.num_frames.value_or(0), progress_options);
  Trajectory ground_truth;
  std::vector<eval::PoseCovariance6> covariances;  // the filter pose block, one per odometry pose
  std::size_t frames = 0, without_pose = 0;
  nlohmann::json stopped;
  try {
    while (auto frame = source->Next()) {
      const LioFrameOutput out = odometry.ProcessFrame(frame->scan, frame->imu, frame->index);
      writer.WriteFrame(out.diagnostics);
      if (out.has_pose) {
        covariances.push_back(out.covariance.topLeftCorner<6, 6>());
        for (const LoopEvent& e : session.AddFrame(out)) {
          if (ctx.verbose) {
            fmt::print(stderr, "pgff run: frame {}: loop committed, keyframe {} -> {} (hypothesis {})\n",
                       e.commit_frame, e.query_keyframe, e.match_keyframe, e.hypothesis_id);
          }
        }
        if (IsSnapshotFrame(frame->index, info.num_frames)) WriteSnapshot(writer.dir() / "snapshots", out, T_imu_lidar);
      } else {
        ++without_pose;
      }
      if (frame->T_world_body_gt) ground_truth.Add(frame->scan.EndStampNs(), *frame->T_world_body_gt);
      progress.Update(++frames);
    }
  } catch (const InputError& e) {
    // Keep what was computed (DESIGN.md 1.6): write it, then report where the input broke.
    stopped = {{"error", e.what()}, {"after_frames", frames}};
  }
  progress.Finish();
  // Whatever stopped the input, what was mapped so far is written (DESIGN.md 1.6).
  nlohmann::json map_stats;
  const Trajectory estimate = WriteMappingOutputs(session, writer, map_stats);
  const Trajectory& odometry_poses = session.odometry();
  PGFF_CHECK(odometry_poses.Size() == covariances.size(), "{} odometry poses but {} covariances",
             odometry_poses.Size(), covariances.size());
  eval::WritePoseCovariancesCsv(writer.dir() / "odometry_covariance.csv",
                                {odometry_poses.stamps_ns, covariances});
  nlohmann::json manifest;
  manifest["pgff_version"] = VersionString();
  manifest["command_line"] = ctx.argv;
  manifest["input"] = {{"path", o.input}, {"format", info.format}, {"frames_total", info.num_frames.value_or(0)}};
  manifest["method"] = std::string(Spelling(config.run.method));
  manifest["ablation"] = std::string(Spelling(config.consensus.ablation));
  manifest["loop"] = session.Summary();
  manifest["map"] = map_stats;
  manifest["seed"] = config.run.seed;
  manifest["threads"] = config.run.threads;
  manifest["mode"] = std::string(Spelling(lidar_only ? RunMode::kLidarOnly : RunMode::kLidarInertial));
  manifest["counts"] = {{"frames", frames}, {"frames_without_pose", without_pose}, {"poses", estimate.Size()}};
  manifest["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!ground_truth.Empty()) {
    // NEES belongs to the filter: it is computed on the odometry, whose poses the covariances describe.
    manifest["metrics_odometry"] =
        ComputeRunMetrics(ground_truth, odometry_poses, covariances, config.drift_model);
    manifest["metrics"] = session.loop_events().empty() ? manifest["metrics_odometry"]
                                                        : ComputeRunMetrics(ground_truth, estimate, {});
  }
  if (!stopped.is_null()) manifest["stopped"] = stopped;
  writer.WriteRunJson(manifest);
  const double seconds = manifest["wall_time_s"].get<double>();
  fmt::print("pgff run: {} frames in {:.1f} s ({:.1f} frames/s), {} keyframes, {} loops committed, map {} points; "
             "results in {}\n", frames, seconds, frames / std::max(seconds, 1e-9), session.num_keyframes(),
             session.loop_events().size(), map_stats.value("points", std::size_t{0}), o.out);
  if (manifest.contains("metrics") && manifest["metrics"].contains("ate_se3_m")) {
    const auto& m = manifest["metrics"];
    const auto& mo = manifest["metrics_odometry"];
    const auto number = [](const nlohmann::json& j, const char* key) {  // NaN is stored as null
      return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
    };
    const nlohmann::json inc = mo.value("increment_sigma_ratio", nlohmann::json::object());
    fmt::print("pgff run: ATE {:.3f} m (SE(3); odometry only {:.3f} m), drift {:.2f} % over {} m, "
               "pose NEES {:.2f} (filter P) {:.2f} (P + drift model), "
               "frame-to-frame error / sigma {:.2f} (position) {:.2f} (rotation)\n",
               m["ate_se3_m"]["rmse"].get<double>(), mo.contains("ate_se3_m") ? mo["ate_se3_m"]["rmse"].get<double>() : std::nan(""),
               number(m, "drift_percent"), m.value("rpe_delta_m", 0.0), number(mo, "nees_pose_mean"),
               number(mo, "nees_world_mean"), number(inc, "position"), number(inc, "rotation"));
  }
  if (!stopped.is_null()) throw InputError(stopped["error"].get<std::string>() + " (results so far were written)");
  ctx.exit_code = 0;
  return manifest;
}

void AddRunCommand(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "map a recorded or simulated sequence into a results folder");
  sub->add_option("input", o->input, "sequence folder or file")->required();
  sub->add_option("--format", o->format, "auto|sim|kitti|kitti-raw|nclt|ply-dir|pcd-dir|...")->capture_default_str();
  sub->add_option("--config", o->config_file, "YAML config applied after the preset")->check(CLI::ExistingFile);
  sub->add_option("--preset", o->preset, "sensor preset (default: the one the input names, if any)");
  sub->add_option("--method", o->method,
                  fmt::format("{} (default from the config: pgff)", JoinedSpellings<OdometryMethod>()))
      ->check(CLI::IsMember(SpellingList<OdometryMethod>()));
  sub->add_option("--loop", o->loop, JoinedSpellings<LoopMode>())
      ->check(CLI::IsMember(SpellingList<LoopMode>()));
  sub->add_option("--mode", o->mode,
                  fmt::format("{} (auto: lidar-only when there is no IMU)", JoinedSpellings<RunMode>()))
      ->check(CLI::IsMember(SpellingList<RunMode>()));
  sub->add_option("--frames", o->frames, "A:B, half-open frame range");
  sub->add_option("--point-time-unit", o->point_time_unit, "PLY/PCD folders: unit of the per-point time field")
      ->check(CLI::IsMember({"auto", "s", "ms", "us", "ns"}))
      ->capture_default_str();
  sub->add_option("--kitti-raw-imu", o->kitti_raw_imu, "KITTI raw IMU axes: xyz (body) or flu")
      ->check(CLI::IsMember({"xyz", "flu"}))
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "random seed (default from the config)");
  sub->add_option("--threads", o->threads, "worker threads, 0 = all cores (results do not depend on it)");
  sub->add_option("--out", o->out, "results folder")->capture_default_str();
  sub->callback([o, &ctx] { RunCommand(*o, ctx); });
}

}  // namespace pgff::cli

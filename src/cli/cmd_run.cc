// `pgff run INPUT`: odometry over a recorded or simulated sequence into the results folder (DESIGN.md
// section 5), with the methods uniform (FAST-LIO2-equivalent), gnc, pgff and pgff-gnc. Loop closure
// (issue 6) is not built yet: the run says so and maps with odometry only.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "commands.h"
#include "pgff/app/config.h"
#include "pgff/app/progress.h"
#include "pgff/app/results_writer.h"
#include "pgff/common/error.h"
#include "pgff/common/rng.h"
#include "pgff/features/pgff_weighting.h"
#include "pgff/common/version.h"
#include "pgff/lie/so3.h"
#include "pgff/loaders/open_sequence.h"
#include "pgff/odometry/lio.h"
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
  if (!o.method.empty()) config.run.method = o.method;
  if (!o.loop.empty()) config.hypotheses.mode = o.loop;
  if (o.seed >= 0) config.run.seed = o.seed;
  if (o.threads > 0) config.run.threads = o.threads;
  ValidateOrThrow(config, o.config_file.empty() ? "defaults and flags" : o.config_file);
  return config;
}

LioParams MakeLioParams(const PgffConfig& c) {
  LioParams p;
  p.imu = c.imu;
  p.preprocess = c.preprocess;
  p.map = c.local_map;
  p.iekf = c.iekf;
  p.gnc = c.gnc;
  p.use_gnc = c.run.method == "gnc" || c.run.method == "pgff-gnc";
  p.blind_m = c.sensor.blind_m;
  p.max_range_m = c.sensor.max_range_m;
  return p;
}

Eigen::Isometry3d ConfigExtrinsic(const SensorParams& s) {
  const Eigen::Vector3d rpy = s.rpy_imu_lidar_deg * M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = lie::RotationFromRollPitchYaw(rpy.x(), rpy.y(), rpy.z());
  T.translation() = s.t_imu_lidar_m;
  return T;
}

std::unique_ptr<PointWeighting> MakeWeighting(const PgffConfig& config) {
  if (config.run.method != "pgff" && config.run.method != "pgff-gnc") return nullptr;
  // The particles' random stream: derived from the run seed, independent of any other stream.
  const std::uint64_t seed = Rng(static_cast<std::uint64_t>(config.run.seed)).Split(0x9FF).NextU64();
  return std::make_unique<PgffWeighting>(config.surprise, config.consensus, seed);
}

}  // namespace

nlohmann::json RunCommand(const RunOptions& o, Context& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  auto source = loaders::OpenSequence(o.input, o.format, loaders::FrameRange::Parse(o.frames));
  const loaders::SequenceInfo& info = source->Info();
  const PgffConfig config = ResolveConfig(o, info);
  if (!info.has_imu) throw InputError(fmt::format("{}: no IMU stream; LiDAR-only mode is issue 10", o.input));
  if (config.hypotheses.mode != "off" && !ctx.quiet) {
    fmt::print(stderr, "pgff run: loop closure is not built yet (issue 6): running odometry only (--loop off)\n");
  }
  for (const std::string& w : info.warnings) fmt::print(stderr, "pgff run: warning: {}\n", w);
  const Eigen::Isometry3d T_imu_lidar = info.extrinsic_known ? info.T_imu_lidar : ConfigExtrinsic(config.sensor);
  LioOdometry odometry(MakeLioParams(config), T_imu_lidar, MakeWeighting(config));
  ResultsWriter writer(o.out, config);
  ProgressOptions progress_options;
  progress_options.enabled = !ctx.quiet;
  ProgressReporter progress("run", info.num_frames.value_or(0), progress_options);
  Trajectory estimate, ground_truth;
  std::vector<state::Cov> covariances;
  std::size_t frames = 0, without_pose = 0;
  nlohmann::json stopped;
  try {
    while (auto frame = source->Next()) {
      const LioFrameOutput out = odometry.ProcessFrame(frame->scan, frame->imu, frame->index);
      writer.WriteFrame(out.diagnostics);
      if (out.has_pose) {
        estimate.Add(out.diagnostics.stamp_ns, out.state.T_world_imu());
        covariances.push_back(out.covariance);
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
  writer.WriteTrajectories(estimate, estimate);
  nlohmann::json manifest;
  manifest["pgff_version"] = VersionString();
  manifest["command_line"] = ctx.argv;
  manifest["input"] = {{"path", o.input}, {"format", info.format}, {"frames_total", info.num_frames.value_or(0)}};
  manifest["method"] = config.run.method;
  manifest["ablation"] = config.consensus.ablation;
  manifest["loop"] = "off (loop closure not built yet)";
  manifest["seed"] = config.run.seed;
  manifest["threads"] = config.run.threads;
  manifest["mode"] = "lidar-inertial";
  manifest["counts"] = {{"frames", frames}, {"frames_without_pose", without_pose}, {"poses", estimate.Size()}};
  manifest["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!ground_truth.Empty()) manifest["metrics"] = ComputeRunMetrics(ground_truth, estimate, covariances);
  if (!stopped.is_null()) manifest["stopped"] = stopped;
  writer.WriteRunJson(manifest);
  const double seconds = manifest["wall_time_s"].get<double>();
  fmt::print("pgff run: {} frames in {:.1f} s ({:.1f} frames/s), results in {}\n", frames, seconds,
             frames / std::max(seconds, 1e-9), o.out);
  if (manifest.contains("metrics") && manifest["metrics"].contains("ate_se3_m")) {
    const auto& m = manifest["metrics"];
    fmt::print("pgff run: ATE {:.3f} m (SE(3)), drift {:.2f} % over {} m, pose NEES {:.2f}\n",
               m["ate_se3_m"]["rmse"].get<double>(), m.value("drift_percent", std::nan("")),
               m.value("rpe_delta_m", 0.0), m.value("nees_pose_mean", std::nan("")));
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
  sub->add_option("--method", o->method, "pgff|uniform|gnc|pgff-gnc (default from the config: pgff)")
      ->check(CLI::IsMember({"pgff", "uniform", "gnc", "pgff-gnc"}));
  sub->add_option("--loop", o->loop, "deferred|immediate|off")->check(CLI::IsMember({"deferred", "immediate", "off"}));
  sub->add_option("--frames", o->frames, "A:B, half-open frame range");
  sub->add_option("--seed", o->seed, "random seed (default from the config)");
  sub->add_option("--threads", o->threads, "worker threads (results do not depend on it)");
  sub->add_option("--out", o->out, "results folder")->capture_default_str();
  sub->callback([o, &ctx] { RunCommand(*o, ctx); });
}

}  // namespace pgff::cli

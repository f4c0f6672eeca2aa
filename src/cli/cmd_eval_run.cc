// `pgff eval run DIR [--gt FILE|SIMDIR]`: the metrics of a results folder of `pgff run` (issue 6): ATE and
// drift before loop closure (odometry_tum.txt) and after (trajectory_tum.txt), loop precision / recall / F1
// with the paper's 2 m / 5 deg rule (eval/loop_metrics.h), written to DIR/eval.json and printed.
//
// Ground truth: --gt a TUM file (matched by stamp), a KITTI poses file (pose k = frame k), or a simulator
// folder (its gt_scan_end_tum.txt and loops_gt.csv); without --gt, the run's input when it was a simulator
// folder. True revisits come from loops_gt.csv when there is one, else from the ground-truth poses
// (--loop-radius, --loop-min-gap, as the simulator computes them).
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "eval_run.h"
#include "pgff/app/config_loader.h"
#include "pgff/common/csv.h"
#include "pgff/common/error.h"
#include "pgff/eval/association.h"
#include "pgff/eval/loop_metrics.h"
#include "pgff/eval/pose_covariance_io.h"
#include "pgff/eval/trajectory_io.h"
#include "pgff/sim/revisits.h"
#include "run_metrics.h"

namespace pgff::cli {

namespace {

namespace fs = std::filesystem;

// frames.csv: frame index -> scan end stamp.
std::vector<TimeNs> FrameStamps(const fs::path& dir) {
  const fs::path path = dir / "frames.csv";
  if (!fs::is_regular_file(path))
    throw InputError(fmt::format("{}: not a results folder of `pgff run` (no frames.csv)", dir.string()));
  std::vector<TimeNs> stamps;
  const CsvTable csv = ReadCsvTable(path);
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const auto index = static_cast<std::size_t>(csv.Integer(k, 0));
    if (stamps.size() <= index) stamps.resize(index + 1, -1);
    stamps[index] = csv.Integer(k, 1);
  }
  return stamps;
}

struct GroundTruth {
  Trajectory poses;   ///< stamped
  fs::path loops_gt;  ///< empty: compute revisits
  std::string description;
};

GroundTruth ResolveGroundTruth(const EvalRunArgs& a, const std::vector<TimeNs>& frame_stamps) {
  fs::path gt = a.gt;
  const fs::path run_json = fs::path(a.dir) / "run.json";
  if (gt.empty() && fs::is_regular_file(run_json)) {
    const nlohmann::json run =
        nlohmann::json::parse(std::ifstream(run_json), nullptr, /*allow_exceptions=*/false);
    const std::string input = run.is_object() && run.contains("input") ? run["input"].value("path", "") : "";
    if (!input.empty() && fs::is_regular_file(fs::path(input) / "gt_scan_end_tum.txt")) gt = input;
  }
  if (gt.empty())
    throw InputError(fmt::format("{}: no --gt given and the run's input has no ground truth", a.dir));
  GroundTruth out;
  if (fs::is_directory(gt)) {
    out.poses = eval::ReadTum(gt / "gt_scan_end_tum.txt");
    if (fs::is_regular_file(gt / "loops_gt.csv")) out.loops_gt = gt / "loops_gt.csv";
  } else if (eval::GuessFormat(gt) == eval::TrajectoryFormat::kKitti) {
    out.poses = eval::ReadKitti(gt);  // pose k is frame k
    out.poses.stamps_ns.clear();
    for (std::size_t k = 0; k < out.poses.Size(); ++k) {
      out.poses.stamps_ns.push_back(k < frame_stamps.size() ? frame_stamps[k] : -1);
    }
  } else {
    out.poses = eval::ReadTum(gt);
  }
  if (!a.loops_gt.empty()) out.loops_gt = a.loops_gt;
  out.description = gt.string();
  return out;
}

// Ground-truth pose of every frame, by stamp (within 1 ms).
std::vector<std::optional<Eigen::Isometry3d>> GtByFrame(const Trajectory& gt,
                                                        const std::vector<TimeNs>& stamps) {
  Trajectory frames;
  for (TimeNs t : stamps) frames.Add(t, Eigen::Isometry3d::Identity());
  std::vector<std::optional<Eigen::Isometry3d>> out(stamps.size());
  const eval::Association assoc = eval::AssociateByStamps(gt, frames, 1'000'000);
  if (!assoc.Ok()) return out;
  for (std::size_t k = 0; k < assoc.Size(); ++k) out[assoc.est_indices[k]] = gt.poses[assoc.ref_indices[k]];
  return out;
}

std::vector<eval::LoopTruth> TrueRevisits(const GroundTruth& gt, const EvalRunArgs& a,
                                          const std::vector<std::optional<Eigen::Isometry3d>>& gt_by_frame,
                                          const std::vector<TimeNs>& stamps) {
  std::vector<eval::LoopTruth> truth;
  if (!gt.loops_gt.empty()) {
    const CsvTable csv = ReadCsvTable(gt.loops_gt);
    for (std::size_t k = 0; k < csv.rows.size(); ++k) {
      eval::LoopTruth t;
      t.query = static_cast<std::size_t>(csv.Integer(k, 0));
      t.match = static_cast<std::size_t>(csv.Integer(k, 1));
      truth.push_back(t);
    }
    return truth;
  }
  // Revisits among the frames with ground truth, mapped back to frame indices.
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> times;
  std::vector<std::size_t> frame_of;
  for (std::size_t f = 0; f < gt_by_frame.size(); ++f) {
    if (!gt_by_frame[f]) continue;
    poses.push_back(*gt_by_frame[f]);
    times.push_back(NsToSeconds(stamps[f] - stamps.front()));
    frame_of.push_back(f);
  }
  for (eval::LoopTruth t : sim::FindTrueRevisits(poses, times, a.loop_radius_m, a.loop_min_gap_s)) {
    t.query = frame_of[t.query];
    t.match = frame_of[t.match];
    truth.push_back(t);
  }
  return truth;
}

std::vector<eval::CommittedLoop> ReadLoopEdges(const fs::path& path) {
  std::vector<eval::CommittedLoop> loops;
  if (!fs::exists(path)) return loops;
  const CsvTable csv = ReadCsvTable(path);
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const auto number = [&](int column) { return csv.Number(k, column); };
    eval::CommittedLoop l;
    l.hypothesis_id = static_cast<int>(csv.Integer(k, 0));
    l.query_frame = static_cast<std::size_t>(csv.Integer(k, 1));
    l.match_frame = static_cast<std::size_t>(csv.Integer(k, 2));
    const Eigen::Quaterniond q(number(12), number(9), number(10), number(11));
    l.T_match_query.linear() = q.normalized().toRotationMatrix();
    l.T_match_query.translation() = Eigen::Vector3d(number(6), number(7), number(8));
    loops.push_back(l);
  }
  return loops;
}

// The drift model the run was made with (its config_resolved.yaml), else the defaults.
eval::DriftModelParams RunDriftModel(const fs::path& dir) {
  PgffConfig config;
  const fs::path path = dir / "config_resolved.yaml";
  if (fs::is_regular_file(path)) ApplyConfigFile(path, config);
  return config.drift_model;
}

// The odometry of a results folder with its filter covariances (odometry_covariance.csv, index-aligned
// with odometry_tum.txt); covariances is empty for folders written before the file existed.
struct OdometryWithCovariance {
  Trajectory poses;
  std::vector<eval::PoseCovariance6> covariances;
};

OdometryWithCovariance ReadOdometry(const fs::path& dir) {
  OdometryWithCovariance o;
  o.poses = eval::ReadTum(dir / "odometry_tum.txt");
  const fs::path path = dir / "odometry_covariance.csv";
  if (!fs::is_regular_file(path)) return o;
  eval::StampedPoseCovariances c = eval::ReadPoseCovariancesCsv(path);
  if (c.stamps_ns != o.poses.stamps_ns) {
    throw InputError(fmt::format("{}: {} rows whose stamps are not those of the {} poses of odometry_tum.txt",
                                 path.string(), c.stamps_ns.size(), o.poses.Size()));
  }
  o.covariances = std::move(c.covariances);
  return o;
}

nlohmann::json LoopJson(const eval::LoopMetrics& m) {
  nlohmann::json j = {{"committed", m.committed},
                      {"true_positives", m.true_positives},
                      {"false_positives", m.false_positives},
                      {"revisit_events", m.events},
                      {"events_found", m.events_found},
                      {"false_negatives", m.events - m.events_found},
                      {"precision", m.precision},
                      {"recall", m.recall},
                      {"f1", m.f1}};
  for (const eval::LoopVerdict& v : m.verdicts) {
    j["loops"].push_back({{"hypothesis_id", v.hypothesis_id},
                          {"translation_error_m", v.translation_error_m},
                          {"rotation_error_deg", v.rotation_error_deg},
                          {"true_positive", v.true_positive},
                          {"note", v.note}});
  }
  return j;
}

void RunEvalRun(const EvalRunArgs& a, Context& ctx) {
  const nlohmann::json out = EvaluateRunFolder(a);
  const auto ate = [](const nlohmann::json& m) {
    return m.contains("ate_se3_m") ? m["ate_se3_m"]["rmse"].get<double>() : std::nan("");
  };
  fmt::print("ATE (SE(3) rmse): odometry {:.4f} m, after loop closure {:.4f} m\n", ate(out["odometry"]),
             ate(out["final"]));
  const nlohmann::json& o = out["odometry"];
  if (o.contains("nees_world_mean") && o["nees_world_mean"].is_number()) {
    fmt::print(
        "pose NEES of the odometry (6 is consistent): {:.2f} against P + the map's drift (drift_model), "
        "{:.1f} against the filter P alone\n",
        o["nees_world_mean"].get<double>(), o.value("nees_pose_mean", std::nan("")));
  }
  const nlohmann::json& loops = out["loops"];
  fmt::print(
      "loops: {} committed, TP {} FP {}, revisit events {} (found {}, FN {}), precision {:.3f} recall {:.3f} "
      "F1 {:.3f}\n",
      loops["committed"].get<int>(), loops["true_positives"].get<int>(), loops["false_positives"].get<int>(),
      loops["revisit_events"].get<int>(), loops["events_found"].get<int>(),
      loops["false_negatives"].get<int>(), loops["precision"].get<double>(), loops["recall"].get<double>(),
      loops["f1"].get<double>());
  fmt::print("written: {}\n", (fs::path(a.dir) / "eval.json").string());
  ctx.exit_code = 0;
}

}  // namespace

nlohmann::json EvaluateRunFolder(const EvalRunArgs& a) {
  const fs::path dir(a.dir);
  const std::vector<TimeNs> stamps = FrameStamps(dir);
  const GroundTruth gt = ResolveGroundTruth(a, stamps);
  const auto gt_by_frame = GtByFrame(gt.poses, stamps);
  nlohmann::json out;
  out["ground_truth"] = gt.description;
  const OdometryWithCovariance odometry = ReadOdometry(dir);
  out["odometry"] = ComputeRunMetrics(gt.poses, odometry.poses, odometry.covariances, RunDriftModel(dir));
  out["final"] = ComputeRunMetrics(gt.poses, eval::ReadTum(dir / "trajectory_tum.txt"), {});
  const auto truth = TrueRevisits(gt, a, gt_by_frame, stamps);
  const eval::LoopMetrics loops =
      eval::EvaluateLoops(ReadLoopEdges(dir / "loop_edges.csv"), truth, gt_by_frame);
  out["loops"] = LoopJson(loops);
  out["loops"]["truth_source"] =
      gt.loops_gt.empty() ? "computed from ground-truth poses" : gt.loops_gt.string();
  std::ofstream(dir / "eval.json") << out.dump(2) << "\n";
  return out;
}

namespace {

// One results folder for the drift fit: its odometry and covariances matched to its ground truth by stamp.
// gt: as `pgff eval run --gt` (a TUM or KITTI file or a simulator folder); empty: the run's input.
eval::DriftFitRun FitRunOf(const std::string& dir, const std::string& gt_path) {
  EvalRunArgs a;
  a.dir = dir;
  a.gt = gt_path;
  const GroundTruth gt = ResolveGroundTruth(a, FrameStamps(dir));
  const OdometryWithCovariance odometry = ReadOdometry(dir);
  if (odometry.covariances.empty()) {
    throw InputError(
        fmt::format("{}: no odometry_covariance.csv (written by `pgff run` since the drift model)", dir));
  }
  MatchedPoses matched = MatchByStamp(gt.poses, odometry.poses, odometry.covariances);
  if (!matched.failure.empty()) throw InputError(fmt::format("{}: {}", dir, matched.failure));
  eval::DriftFitRun run;
  run.ref = std::move(matched.gt);
  run.est = std::move(matched.est);
  run.filter = std::move(matched.covariances);
  return run;
}

struct DriftFitArgs {
  std::vector<std::string> train, test;
  std::vector<std::string> gt;  ///< empty, or one per folder: the training folders first, then --test's
};

double WorldNees(const eval::DriftFitRun& r, const eval::DriftModelParams& rates) {
  return eval::ComputeAnchoredPoseNees(r.ref, r.est, eval::WorldCovariances(r.est, r.filter, rates)).mean;
}

void RunDriftFit(const DriftFitArgs& a, Context& ctx) {
  std::vector<eval::DriftFitRun> train, test;
  const std::size_t folders = a.train.size() + a.test.size();
  if (!a.gt.empty() && a.gt.size() != folders) {
    throw InputError(
        fmt::format("--gt: {} files for {} results folders (give one per folder, training folders "
                    "first, or none to read the truth from simulator inputs)",
                    a.gt.size(), folders));
  }
  const auto gt_of = [&](std::size_t k) { return a.gt.empty() ? std::string() : a.gt[k]; };
  for (std::size_t k = 0; k < a.train.size(); ++k) train.push_back(FitRunOf(a.train[k], gt_of(k)));
  for (std::size_t k = 0; k < a.test.size(); ++k)
    test.push_back(FitRunOf(a.test[k], gt_of(a.train.size() + k)));
  const eval::DriftFit fit = eval::FitDriftModel(train);
  fmt::print(
      "drift fit over {} runs, {} poses: rot_sigma_deg_per_sqrt_m {:.4g}, pos_sigma_m_per_sqrt_m {:.4g} "
      "(log-likelihood {:.1f})\n",
      train.size(), fit.poses, fit.rates.rot_sigma_deg_per_sqrt_m, fit.rates.pos_sigma_m_per_sqrt_m,
      fit.log_likelihood);
  const auto print = [&](const char* role, const std::string& dir, const eval::DriftFitRun& r) {
    const std::vector<eval::PoseCovariance6> world = eval::WorldCovariances(r.est, r.filter, fit.rates);
    fmt::print("  {} {}: NEES filter P {:.1f}, P + drift (fitted) {:.2f}, P + drift (run's config) {:.2f}\n",
               role, dir, eval::ComputeAnchoredPoseNees(r.ref, r.est, r.filter).mean,
               eval::ComputeAnchoredPoseNees(r.ref, r.est, world).mean, WorldNees(r, RunDriftModel(dir)));
    // The last pose: error per axis against the fitted model's sigma per axis.
    const eval::AnchoredPoseErrors anchored = eval::ComputeAnchoredPoseErrors(r.ref, r.est);
    const Eigen::Matrix<double, 6, 1>& e = anchored.errors.back();
    const eval::PoseCovariance6 S = eval::AnchorCovariance(world.back(), anchored.R_align);
    const Eigen::Matrix<double, 6, 1> sigma = S.diagonal().cwiseSqrt();
    constexpr double kDeg = 180.0 / M_PI;
    fmt::print(
        "      last pose: rotation error ({:.3f}, {:.3f}, {:.3f}) deg (body), sigma ({:.3f}, {:.3f}, "
        "{:.3f}); position "
        "error ({:.4f}, {:.4f}, {:.4f}) m (world), sigma ({:.4f}, {:.4f}, {:.4f})\n",
        e(0) * kDeg, e(1) * kDeg, e(2) * kDeg, sigma(0) * kDeg, sigma(1) * kDeg, sigma(2) * kDeg, e(3), e(4),
        e(5), sigma(3), sigma(4), sigma(5));
  };
  for (std::size_t k = 0; k < train.size(); ++k) print("train", a.train[k], train[k]);
  for (std::size_t k = 0; k < test.size(); ++k) print("test ", a.test[k], test[k]);
  fmt::print("config:\ndrift_model:\n  rot_sigma_deg_per_sqrt_m: {:.4g}\n  pos_sigma_m_per_sqrt_m: {:.4g}\n",
             fit.rates.rot_sigma_deg_per_sqrt_m, fit.rates.pos_sigma_m_per_sqrt_m);
  ctx.exit_code = 0;
}

}  // namespace

void AddEvalDriftFitCommand(CLI::App& eval_app, Context& ctx) {
  auto a = std::make_shared<DriftFitArgs>();
  CLI::App* fit = eval_app.add_subcommand(
      "drift-fit",
      "fit the odometry drift model (NEES in the world frame) to results folders with ground truth");
  fit->add_option("dirs", a->train, "results folders of `pgff run` to fit on")
      ->required()
      ->check(CLI::ExistingDirectory);
  fit->add_option("--test", a->test, "held-out results folders: their NEES with the fitted rates")
      ->check(CLI::ExistingDirectory);
  fit->add_option("--gt", a->gt,
                  "ground truth per folder, training folders first (TUM or KITTI poses, or a simulator "
                  "folder); default: each run's input when it is a simulator folder")
      ->check(CLI::ExistingPath);
  fit->callback([a, &ctx] { RunDriftFit(*a, ctx); });
}

void AddEvalRunCommand(CLI::App& eval_app, Context& ctx) {
  auto a = std::make_shared<EvalRunArgs>();
  CLI::App* run =
      eval_app.add_subcommand("run", "metrics of a results folder (ATE before/after loops, loop P/R/F1)");
  run->add_option("dir", a->dir, "results folder of `pgff run`")->required()->check(CLI::ExistingDirectory);
  run->add_option("--gt", a->gt,
                  "ground truth: TUM or KITTI poses file, or a simulator folder (default: the run's "
                  "input when it is one)");
  run->add_option("--loops-gt", a->loops_gt, "true revisits (loops_gt.csv layout)")->check(CLI::ExistingFile);
  run->add_option("--loop-radius", a->loop_radius_m, "revisit distance when computed from poses (m)")
      ->capture_default_str();
  run->add_option("--loop-min-gap", a->loop_min_gap_s, "revisit minimum time gap when computed (s)")
      ->capture_default_str();
  run->callback([a, &ctx] { RunEvalRun(*a, ctx); });
}

}  // namespace pgff::cli

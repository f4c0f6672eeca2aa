// `pgff eval run DIR [--gt FILE|SIMDIR]` (issue 6) and `pgff eval drift-fit DIR... [--test DIR...]`: argument
// parsing and printing; the evaluation itself is app/evaluate_run.h and app/drift_fit.h.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "pgff/app/drift_fit.h"
#include "pgff/app/evaluate_run.h"
#include "pgff/results/layout.h"

namespace pgff::cli {

namespace {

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
  fmt::print("written: {}\n", (std::filesystem::path(a.dir) / results::kEvalJson).string());
  ctx.exit_code = 0;
}

void PrintFolder(const char* role, const DriftFitFolderResult& r) {
  fmt::print("  {} {}: NEES filter P {:.1f}, P + drift (fitted) {:.2f}, P + drift (run's config) {:.2f}\n",
             role, r.dir, r.nees_filter, r.nees_fitted, r.nees_config);
  constexpr double kDeg = 180.0 / M_PI;
  const Eigen::Matrix<double, 6, 1>& e = r.last_error;
  const Eigen::Matrix<double, 6, 1>& sigma = r.last_sigma;
  fmt::print(
      "      last pose: rotation error ({:.3f}, {:.3f}, {:.3f}) deg (body), sigma ({:.3f}, {:.3f}, "
      "{:.3f}); position "
      "error ({:.4f}, {:.4f}, {:.4f}) m (world), sigma ({:.4f}, {:.4f}, {:.4f})\n",
      e(0) * kDeg, e(1) * kDeg, e(2) * kDeg, sigma(0) * kDeg, sigma(1) * kDeg, sigma(2) * kDeg, e(3), e(4),
      e(5), sigma(3), sigma(4), sigma(5));
}

void RunDriftFit(const DriftFitFolders& a, Context& ctx) {
  const DriftFitReport report = FitDriftModelToFolders(a);
  const eval::DriftFit& fit = report.fit;
  fmt::print(
      "drift fit over {} runs, {} poses: rot_sigma_deg_per_sqrt_m {:.4g}, pos_sigma_m_per_sqrt_m {:.4g} "
      "(log-likelihood {:.1f})\n",
      report.train.size(), fit.poses, fit.rates.rot_sigma_deg_per_sqrt_m, fit.rates.pos_sigma_m_per_sqrt_m,
      fit.log_likelihood);
  for (const DriftFitFolderResult& r : report.train) PrintFolder("train", r);
  for (const DriftFitFolderResult& r : report.test) PrintFolder("test ", r);
  fmt::print("config:\ndrift_model:\n  rot_sigma_deg_per_sqrt_m: {:.4g}\n  pos_sigma_m_per_sqrt_m: {:.4g}\n",
             fit.rates.rot_sigma_deg_per_sqrt_m, fit.rates.pos_sigma_m_per_sqrt_m);
  ctx.exit_code = 0;
}

}  // namespace
void AddEvalDriftFitCommand(CLI::App& eval_app, Context& ctx) {
  auto a = std::make_shared<DriftFitFolders>();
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

#include "pgff/app/drift_fit.h"

#include <fmt/format.h>

#include "evaluate_run_internal.h"
#include "pgff/eval/run_metrics.h"
#include "pgff/common/error.h"
#include "pgff/eval/nees.h"
#include "pgff/results/folder.h"

namespace pgff {

namespace {

// One results folder for the drift fit: its odometry and covariances matched to its ground truth by stamp.
eval::DriftFitRun FitRunOf(const std::string& dir, const std::string& gt_path) {
  const detail::GroundTruth gt = detail::ResolveGroundTruth(dir, gt_path, "", results::ReadFrameStamps(dir));
  const results::OdometryWithCovariance odometry = results::ReadOdometryWithCovariance(dir);
  if (odometry.covariances.empty()) {
    throw InputError(
        fmt::format("{}: no odometry_covariance.csv (written by `pgff run` since the drift model)", dir));
  }
  eval::MatchedPoses matched = eval::MatchByStamp(gt.poses, odometry.poses, odometry.covariances);
  if (!matched.failure.empty()) throw InputError(fmt::format("{}: {}", dir, matched.failure));
  eval::DriftFitRun run;
  run.ref = std::move(matched.gt);
  run.est = std::move(matched.est);
  run.filter = std::move(matched.covariances);
  return run;
}

double WorldNees(const eval::DriftFitRun& r, const eval::DriftModelParams& rates) {
  return eval::ComputeAnchoredPoseNees(r.ref, r.est, eval::WorldCovariances(r.est, r.filter, rates)).mean;
}

DriftFitFolderResult Evaluate(const std::string& dir, const eval::DriftFitRun& r,
                              const eval::DriftModelParams& fitted) {
  const std::vector<eval::PoseCovariance6> world = eval::WorldCovariances(r.est, r.filter, fitted);
  DriftFitFolderResult out;
  out.dir = dir;
  out.nees_filter = eval::ComputeAnchoredPoseNees(r.ref, r.est, r.filter).mean;
  out.nees_fitted = eval::ComputeAnchoredPoseNees(r.ref, r.est, world).mean;
  out.nees_config = WorldNees(r, detail::RunDriftModel(dir));
  // The last pose: error per axis against the fitted model's sigma per axis.
  const eval::AnchoredPoseErrors anchored = eval::ComputeAnchoredPoseErrors(r.ref, r.est);
  out.last_error = anchored.errors.back();
  const eval::PoseCovariance6 S = eval::AnchorCovariance(world.back(), anchored.R_align);
  out.last_sigma = S.diagonal().cwiseSqrt();
  return out;
}

}  // namespace

DriftFitReport FitDriftModelToFolders(const DriftFitFolders& a) {
  const std::size_t folders = a.train.size() + a.test.size();
  if (!a.gt.empty() && a.gt.size() != folders) {
    throw InputError(
        fmt::format("--gt: {} files for {} results folders (give one per folder, training folders "
                    "first, or none to read the truth from simulator inputs)",
                    a.gt.size(), folders));
  }
  const auto gt_of = [&](std::size_t k) { return a.gt.empty() ? std::string() : a.gt[k]; };
  std::vector<eval::DriftFitRun> train, test;
  for (std::size_t k = 0; k < a.train.size(); ++k) train.push_back(FitRunOf(a.train[k], gt_of(k)));
  for (std::size_t k = 0; k < a.test.size(); ++k)
    test.push_back(FitRunOf(a.test[k], gt_of(a.train.size() + k)));
  DriftFitReport report;
  report.fit = eval::FitDriftModel(train);
  for (std::size_t k = 0; k < train.size(); ++k)
    report.train.push_back(Evaluate(a.train[k], train[k], report.fit.rates));
  for (std::size_t k = 0; k < test.size(); ++k)
    report.test.push_back(Evaluate(a.test[k], test[k], report.fit.rates));
  return report;
}

}  // namespace pgff

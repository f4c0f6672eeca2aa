#include "pgff/app/evaluate_run.h"

#include <fmt/format.h>

#include <filesystem>

#include "evaluate_run_internal.h"
#include "pgff/app/config_loader.h"
#include "pgff/common/csv.h"
#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/eval/association.h"
#include "pgff/eval/loop_metrics.h"
#include "pgff/eval/run_metrics.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"
#include "pgff/results/results_writer.h"
#include "pgff/sim/revisits.h"

namespace pgff {

namespace fs = std::filesystem;

namespace detail {

GroundTruth ResolveGroundTruth(const fs::path& dir, const std::string& gt_arg, const std::string& loops_gt,
                               const std::vector<TimeNs>& frame_stamps) {
  fs::path gt = gt_arg;
  if (gt.empty()) {
    const nlohmann::json run = results::ReadJsonFile(dir / results::kRunJson);
    const std::string input = run.is_object() && run.contains("input") ? run["input"].value("path", "") : "";
    if (!input.empty() && fs::is_regular_file(fs::path(input) / results::kSimGroundTruthTum)) gt = input;
  }
  if (gt.empty())
    throw InputError(fmt::format("{}: no --gt given and the run's input has no ground truth", dir.string()));
  GroundTruth out;
  if (fs::is_directory(gt)) {
    out.poses = pgff::ReadTum(gt / results::kSimGroundTruthTum);
    if (fs::is_regular_file(gt / results::kSimLoopsGtCsv)) out.loops_gt = gt / results::kSimLoopsGtCsv;
  } else if (pgff::GuessFormat(gt) == pgff::TrajectoryFormat::kKitti) {
    out.poses = pgff::ReadKitti(gt);  // pose k is frame k
    out.poses.stamps_ns.clear();
    for (std::size_t k = 0; k < out.poses.Size(); ++k) {
      out.poses.stamps_ns.push_back(k < frame_stamps.size() ? frame_stamps[k] : -1);
    }
  } else {
    out.poses = pgff::ReadTrajectory(gt, pgff::GuessFormat(gt));  // TUM or EuRoC
  }
  if (!loops_gt.empty()) out.loops_gt = loops_gt;
  out.description = gt.string();
  return out;
}

eval::DriftModelParams RunDriftModel(const fs::path& dir) {
  PgffConfig config;
  const fs::path path = dir / results::kConfigResolved;
  if (fs::is_regular_file(path)) ApplyConfigFile(path, config);
  return config.drift_model;
}

}  // namespace detail

namespace {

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

std::vector<pgff::LoopTruth> TrueRevisits(const detail::GroundTruth& gt, const EvalRunArgs& a,
                                          const std::vector<std::optional<Eigen::Isometry3d>>& gt_by_frame,
                                          const std::vector<TimeNs>& stamps) {
  std::vector<pgff::LoopTruth> truth;
  if (!gt.loops_gt.empty()) {
    const CsvTable csv = ReadCsvTable(gt.loops_gt);
    for (std::size_t k = 0; k < csv.rows.size(); ++k) {
      pgff::LoopTruth t;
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
  for (pgff::LoopTruth t : sim::FindTrueRevisits(poses, times, a.loop_radius_m, a.loop_min_gap_s)) {
    t.query = frame_of[t.query];
    t.match = frame_of[t.match];
    truth.push_back(t);
  }
  return truth;
}

std::vector<eval::CommittedLoop> CommittedLoops(const fs::path& dir) {
  std::vector<eval::CommittedLoop> loops;
  for (const results::LoopEdgeRecord& e : results::ReadLoopEdgesCsv(dir / results::kLoopEdgesCsv)) {
    eval::CommittedLoop l;
    l.hypothesis_id = e.hypothesis_id;
    l.query_frame = e.query_frame;
    l.match_frame = e.match_frame;
    l.T_match_query = e.T_match_query;
    loops.push_back(l);
  }
  return loops;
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

}  // namespace

nlohmann::json EvaluateRunFolder(const EvalRunArgs& a) {
  const fs::path dir(a.dir);
  std::string status_warning;
  results::RequireRunJson(dir, &status_warning);
  if (!status_warning.empty()) fmt::print(stderr, "pgff eval run: warning: {}\n", status_warning);
  const std::vector<TimeNs> stamps = results::ReadFrameStamps(dir);
  const detail::GroundTruth gt = detail::ResolveGroundTruth(dir, a.gt, a.loops_gt, stamps);
  const auto gt_by_frame = GtByFrame(gt.poses, stamps);
  nlohmann::json out;
  out["ground_truth"] = gt.description;
  const results::OdometryWithCovariance odometry = results::ReadOdometryWithCovariance(dir);
  out["odometry"] =
      eval::ComputeRunMetrics(gt.poses, odometry.poses, odometry.covariances, detail::RunDriftModel(dir));
  out["final"] = eval::ComputeRunMetrics(gt.poses, results::ReadFinalTrajectory(dir), {});
  if (out["odometry"].contains("failure") && out["final"].contains("failure")) {
    // No metric can be computed: an error, not "ATE nan" with exit 0.
    throw InputError(fmt::format("{}: the ground truth does not match the poses of {} ({})", gt.description,
                                 dir.string(), out["final"]["failure"].get<std::string>()));
  }
  const auto truth = TrueRevisits(gt, a, gt_by_frame, stamps);
  const eval::LoopMetrics loops = eval::EvaluateLoops(CommittedLoops(dir), truth, gt_by_frame);
  out["loops"] = LoopJson(loops);
  out["loops"]["truth_source"] =
      gt.loops_gt.empty() ? "computed from ground-truth poses" : gt.loops_gt.string();
  results::WriteEvalJson(dir, out);
  return out;
}

}  // namespace pgff

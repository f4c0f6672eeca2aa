// The loop-closure path of MappingSession end to end: keyframes -> LoopCloser (Scan Context, GICP,
// deferred evidence, eqs 20-24) -> commit -> pose graph -> corrected trajectory, on synthetic routes with
// known truth and drifted odometry (revisit_fixture.h).
#include "pgff/pipeline/mapping_session.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "pgff/eval/metrics.h"
#include "pgff/mapping/map_quality.h"
#include "revisit_fixture.h"

namespace pgff {
namespace {

using pipeline_test::DriftModel;
using pipeline_test::Route;

// A true loop edge is as good as the registration of two scans with 2 cm noise (the loop closer's own
// tests hold verified loops to the same bounds).
constexpr double kLoopTolM = 0.1;
constexpr double kLoopTolDeg = 1.0;

MappingSessionParams SessionParams(LoopMode mode) {
  MappingSessionParams p;
  p.keyframes.distance_m = 3.0;                       // 42 keyframes per lap of the circuit
  p.loop.scan_context.exclude_recent_keyframes = 15;  // 45 m back: beyond the 30 m scan range
  p.loop.hypotheses.mode = mode;
  // The fixture's frames carry no filter covariance (zero), only a known drift: the drift edge model is
  // the honest one for them.
  p.pose_graph.odometry_edges = OdometryEdgeModel::kDrift;
  return p;
}

double AteRmseM(const Trajectory& truth, const Trajectory& estimate) {
  // Both start at the true pose 0: anchored at frame 0, no alignment.
  const eval::AteResult ate = eval::ComputeAte(truth, estimate, eval::Alignment::kNone);
  EXPECT_TRUE(ate.Ok()) << ate.failure;
  return ate.statistics.rmse;
}

double LastPositionErrorM(const Trajectory& truth, const Trajectory& estimate) {
  return (truth.poses.back().translation() - estimate.poses.back().translation()).norm();
}

/// How far a loop edge is from the relative pose of its frames in `T_world_body`: [metres, degrees].
Eigen::Vector2d EdgeError(const std::vector<Eigen::Isometry3d>& T_world_body, std::size_t match_frame,
                          std::size_t query_frame, const Eigen::Isometry3d& T_match_query) {
  const Eigen::Isometry3d T_true = T_world_body[match_frame].inverse() * T_world_body[query_frame];
  const Eigen::Isometry3d error = T_true.inverse() * T_match_query;
  return {error.translation().norm(), loop_test::AngleDeg(error.rotation())};
}

bool SamePoses(const Trajectory& a, const Trajectory& b) {
  if (a.stamps_ns != b.stamps_ns || a.Size() != b.Size()) return false;
  for (std::size_t i = 0; i < a.Size(); ++i) {
    if (a.poses[i].matrix() != b.poses[i].matrix()) return false;
  }
  return true;
}

int HypothesisCount(const nlohmann::json& summary, const char* status) {
  return summary.at("hypotheses").at(status).get<int>();
}

// --- The circuit: one lap plus an overlap, deferred mode, run once for the tests below. ---

constexpr double kCircuitOverlapM = 70.0;

struct CircuitRun {
  Route route;
  std::unique_ptr<MappingSession> session;
  Trajectory corrected;
  std::size_t lap_frames = 0;  ///< frames of the first lap
};

const CircuitRun& DeferredCircuit() {
  static const CircuitRun run = [] {
    CircuitRun r;
    r.route = pipeline_test::CircuitRoute(kCircuitOverlapM, DriftModel{});
    r.lap_frames = r.route.Size() - static_cast<std::size_t>(kCircuitOverlapM);
    r.session =
        std::make_unique<MappingSession>(SessionParams(LoopMode::kDeferred), pipeline_test::TestBodyLidar());
    pipeline_test::Drive(*r.session, pipeline_test::CircuitWorld(), r.route, pipeline_test::TestBodyLidar(),
                         7);
    r.corrected = r.session->CorrectedTrajectory();
    std::printf("circuit: %zu frames, %zu keyframes, %zu loops; summary %s\n", r.route.Size(),
                r.session->num_keyframes(), r.session->loop_events().size(),
                r.session->Summary().dump().c_str());
    return r;
  }();
  return run;
}

TEST(MappingSessionLoops, CommittedRevisitCorrectsTheDriftedTrajectory) {
  const CircuitRun& run = DeferredCircuit();
  const std::vector<LoopEvent>& events = run.session->loop_events();
  ASSERT_FALSE(events.empty());
  for (const LoopEvent& e : events) {
    // A revisit: the query on the second lap, its match on the first; committed after evidence.
    EXPECT_GE(e.query_frame, run.lap_frames - 5) << "hypothesis " << e.hypothesis_id;
    EXPECT_LT(e.match_frame, run.route.Size() - run.lap_frames + 5) << "hypothesis " << e.hypothesis_id;
    EXPECT_GT(e.commit_frame, static_cast<int>(e.query_frame)) << "hypothesis " << e.hypothesis_id;
    const Eigen::Vector2d error =
        EdgeError(run.route.T_world_body_true, e.match_frame, e.query_frame, e.T_match_query);
    EXPECT_LT(error[0], kLoopTolM) << "hypothesis " << e.hypothesis_id;
    EXPECT_LT(error[1], kLoopTolDeg) << "hypothesis " << e.hypothesis_id;
  }
  const nlohmann::json summary = run.session->Summary();
  EXPECT_EQ(summary.at("loop_edges").get<std::size_t>(), events.size());
  EXPECT_EQ(HypothesisCount(summary, "committed"), static_cast<int>(events.size()));

  const Trajectory truth = run.route.Truth();
  const double ate_odometry = AteRmseM(truth, run.session->odometry());
  const double ate_corrected = AteRmseM(truth, run.corrected);
  const double last_odometry = LastPositionErrorM(truth, run.session->odometry());
  const double last_corrected = LastPositionErrorM(truth, run.corrected);
  std::printf("ATE odometry %.3f m, corrected %.3f m; last pose odometry %.3f m, corrected %.3f m\n",
              ate_odometry, ate_corrected, last_odometry, last_corrected);
  // The fixture drifts by metres (DriftModel: 1 % and 0.04 deg/m over ~200 m).
  EXPECT_GT(ate_odometry, 1.0);
  EXPECT_GT(last_odometry, 2.0);
  EXPECT_LT(ate_corrected, 0.5 * ate_odometry);
  EXPECT_LT(last_corrected, 0.25 * last_odometry);
}

// The end of a run builds the map without loops and the corrected map at once (the circuit's store spills
// nothing): the same bytes as the two built alone, and the loops make the map sharper.
TEST(MappingSessionLoops, FinalMapsEqualTheSeparateBuildsAndLoopsSharpenTheMap) {
  const CircuitRun& run = DeferredCircuit();
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const FinalMaps final_maps = run.session->BuildFinalMaps();
  nlohmann::json alone_stats;
  const AttributedCloud alone = run.session->BuildGlobalMap(&alone_stats);
  const nlohmann::json& quality = final_maps.map_quality;
  EXPECT_EQ(quality["before_loops"], *run.session->OdometryMapResidual());
  const MapResidual alone_residual = ComputeMapResidual(alone);
  EXPECT_EQ(quality["after_loops"]["mean_m"].get<double>(), alone_residual.mean_m);
  EXPECT_EQ(quality["after_loops"]["median_m"].get<double>(), alone_residual.median_m);
  EXPECT_EQ(quality["after_loops"]["samples"].get<std::size_t>(), alone_residual.samples);
  EXPECT_EQ(final_maps.stats, alone_stats);
  ASSERT_EQ(final_maps.map.points.size(), alone.points.size());
  for (std::size_t i = 0; i < alone.points.size(); ++i)
    ASSERT_EQ(final_maps.map.points[i], alone.points[i]) << i;
  std::printf("map residual before loops %s, after %s\n", quality["before_loops"].dump().c_str(),
              quality["after_loops"].dump().c_str());
  EXPECT_LT(quality["after_loops"]["mean_m"].get<double>(), quality["before_loops"]["mean_m"].get<double>());
}

// Why MappingSession never hands corrected poses back to the loop closer (LoopCloser keeps no
// UpdateKeyframePoses): hypotheses live in odometry poses relative to their query keyframe, so loops
// created after a correction are still found and still right, and the optimised graph agrees with them.
TEST(MappingSessionLoops, LoopsAfterACorrectionAreStillFoundAndRight) {
  const CircuitRun& run = DeferredCircuit();
  const std::vector<LoopEvent>& events = run.session->loop_events();
  ASSERT_FALSE(events.empty());
  const int first_correction_frame = events.front().commit_frame;
  int later = 0;
  for (const LoopEvent& e : events) {
    if (static_cast<int>(e.query_frame) <= first_correction_frame) continue;
    ++later;
    const Eigen::Vector2d error =
        EdgeError(run.route.T_world_body_true, e.match_frame, e.query_frame, e.T_match_query);
    EXPECT_LT(error[0], kLoopTolM) << "hypothesis " << e.hypothesis_id;
    EXPECT_LT(error[1], kLoopTolDeg) << "hypothesis " << e.hypothesis_id;
    // The corrected trajectory satisfies the edge (odometry alone is off by the drift).
    const Eigen::Vector2d residual =
        EdgeError(run.corrected.poses, e.match_frame, e.query_frame, e.T_match_query);
    EXPECT_LT(residual[0], kLoopTolM) << "hypothesis " << e.hypothesis_id;
    EXPECT_LT(residual[1], kLoopTolDeg) << "hypothesis " << e.hypothesis_id;
  }
  EXPECT_GT(later, 0) << "no loop was created after the first correction at frame " << first_correction_frame;
}

// --- The aliased street: no true revisit, so every hypothesis is false. ---

struct StreetRun {
  Route route;
  std::unique_ptr<MappingSession> session;
  nlohmann::json summary;
};

// Through A, then B, and on for 100 m: longer than T_max (100 frames) after the alias shows up in B.
StreetRun RunStreet(MappingSessionParams params) {
  StreetRun run;
  run.route = pipeline_test::AliasedStreetRoute(-20.0, pipeline_test::kAliasOffsetXM + 100.0, DriftModel{});
  run.session = std::make_unique<MappingSession>(params, pipeline_test::TestBodyLidar());
  pipeline_test::Drive(*run.session, pipeline_test::AliasedStreetWorld(), run.route,
                       pipeline_test::TestBodyLidar(), 7);
  run.summary = run.session->Summary();
  std::printf("street (%s): %zu loops; summary %s\n",
              std::string(Spelling(params.loop.hypotheses.mode)).c_str(), run.session->loop_events().size(),
              run.summary.dump().c_str());
  return run;
}

MappingSessionParams WithoutOdometryGate(LoopMode mode) {
  MappingSessionParams p = SessionParams(mode);
  p.loop.verification.odometry_gate_fraction = 0.0;
  return p;
}

// Default parameters: B's keyframes are 200 m from A's by odometry after 200 m of driving, far beyond
// what the gate allows (5 % of the path + 10 m), so the alias is never even registered.
TEST(MappingSessionLoops, OdometryGateKeepsTheAliasOut) {
  const StreetRun run = RunStreet(SessionParams(LoopMode::kDeferred));
  EXPECT_GT(run.summary.at("odometry_gated").get<int>(), 0);
  EXPECT_EQ(HypothesisCount(run.summary, "created"), 0);
  EXPECT_TRUE(run.session->loop_events().empty());
  EXPECT_TRUE(SamePoses(run.session->CorrectedTrajectory(), run.session->odometry()));
}

// Without the gate the alias fools Scan Context and GICP and becomes a hypothesis. The frames that follow
// see B's own boxes where A had others, so the evidence (eqs 21-22) never reaches tau_commit (here the
// posterior ratio peaks near 16, against 50), and the hypothesis is resolved as expired (T_max) without a
// commit. (The margin depends on how far the alias stays aliased; that is why the odometry gate is on by
// default.)
TEST(MappingSessionLoops, DeferredModeDoesNotCommitTheAlias) {
  const StreetRun run = RunStreet(WithoutOdometryGate(LoopMode::kDeferred));
  const int created = HypothesisCount(run.summary, "created");
  EXPECT_GT(created, 0);
  EXPECT_EQ(HypothesisCount(run.summary, "committed"), 0);
  EXPECT_EQ(HypothesisCount(run.summary, "pending"), 0);
  EXPECT_EQ(HypothesisCount(run.summary, "rejected") + HypothesisCount(run.summary, "pruned") +
                HypothesisCount(run.summary, "expired"),
            created);
  EXPECT_TRUE(run.session->loop_events().empty());
  EXPECT_TRUE(SamePoses(run.session->CorrectedTrajectory(), run.session->odometry()));
}

// The same alias in immediate mode (the paper's baseline): committed at verification, so the graph pulls
// the graph towards a place 200 m away (the Cauchy loss on loop edges keeps the damage to decimetres).
TEST(MappingSessionLoops, ImmediateModeCommitsTheAlias) {
  const StreetRun run = RunStreet(WithoutOdometryGate(LoopMode::kImmediate));
  const std::vector<LoopEvent>& events = run.session->loop_events();
  ASSERT_FALSE(events.empty());
  for (const LoopEvent& e : events) {
    EXPECT_EQ(e.commit_frame, static_cast<int>(e.query_frame));
    EXPECT_GT(EdgeError(run.route.T_world_body_true, e.match_frame, e.query_frame, e.T_match_query)[0],
              100.0);
  }
  const Trajectory corrected = run.session->CorrectedTrajectory();
  double max_shift_m = 0.0;
  for (std::size_t f = 0; f < corrected.Size(); ++f) {
    max_shift_m =
        std::max(max_shift_m,
                 (corrected.poses[f].translation() - run.session->odometry().poses[f].translation()).norm());
  }
  std::printf("immediate alias: trajectory moved by up to %.2f m\n", max_shift_m);
  EXPECT_FALSE(SamePoses(corrected, run.session->odometry()));
}

}  // namespace
}  // namespace pgff

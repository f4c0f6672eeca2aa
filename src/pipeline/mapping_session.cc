#include "pgff/pipeline/mapping_session.h"

#include <fmt/format.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "pgff/common/error.h"
#include "pgff/graph/frame_correction.h"
#include "pgff/graph/information.h"
#include "pgff/mapping/global_map.h"
#include "pgff/mapping/map_quality.h"

namespace pgff {

namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

MappingSession::MappingSession(const MappingSessionParams& params, const Eigen::Isometry3d& T_body_lidar)
    : params_(params),
      T_body_lidar_(T_body_lidar),
      loops_on_(params.loop.hypotheses.mode != LoopMode::kOff),
      selector_(params.keyframes),
      store_(params.keyframes),
      graph_(params.pose_graph) {
  if (loops_on_) loop_closer_ = std::make_unique<LoopCloser>(params.loop);
}

lie::Matrix6d OdometryEdgeInformation(const MappingSessionParams& params, const Eigen::Isometry3d& T_i_j,
                                      const lie::Matrix6d& covariance_i_xi, const lie::Matrix6d& covariance_j_xi) {
  if (params.pose_graph.odometry_edges == OdometryEdgeModel::kFilter) {
    return OdometryInformation(RelativePoseCovariance(covariance_i_xi, covariance_j_xi, T_i_j),
                               params.pose_graph);
  }
  const double d_m = T_i_j.translation().norm();
  const double sigma_t = params.odometry_drift_fraction * d_m;
  const double sigma_r = params.odometry_drift_deg_per_m * d_m * M_PI / 180.0;
  lie::Matrix6d cov = lie::Matrix6d::Zero();
  cov.diagonal() << sigma_t * sigma_t, sigma_t * sigma_t, sigma_t * sigma_t, sigma_r * sigma_r,
      sigma_r * sigma_r, sigma_r * sigma_r;
  return OdometryInformation(cov, params.pose_graph);  // floored: never singular
}

// A strided subsample of the registration points in the body frame: the loop closer's evidence (eq 21).
std::vector<Eigen::Vector3f> MappingSession::EvidencePoints(const LioFrameOutput& out) const {
  const std::vector<std::size_t>& idx = out.registration_indices;
  const std::size_t stride = std::max<std::size_t>(1, idx.size() / std::max(1, params_.evidence_points));
  std::vector<Eigen::Vector3f> points;
  points.reserve(idx.size() / stride + 1);
  const Eigen::Isometry3f T = T_body_lidar_.cast<float>();
  for (std::size_t k = 0; k < idx.size(); k += stride)
    points.push_back(T * out.deskewed_scan.points_lidar[idx[k]]);
  return points;
}

void MappingSession::AddKeyframe(const LioFrameOutput& out, std::size_t frame) {
  KeyframeScanSource source;
  source.scan = &out.deskewed_scan;
  source.T_body_lidar = T_body_lidar_;
  if (!out.weights.weight.empty()) {
    source.weights = &out.weights;
    source.weight_indices = &out.registration_indices;
  }
  const Eigen::Isometry3d& T_world_body = odometry_.poses.back();
  const lie::Matrix6d covariance_xi =
      PoseCovarianceFromFilter(out.covariance.topLeftCorner<6, 6>(), T_world_body.rotation());
  const int id = store_.Add(source, frame);
  if (id == 0) {
    graph_.AddNode(id, T_world_body);
  } else {
    // After a correction a new node starts from its predecessor's corrected pose, not from odometry.
    const Eigen::Isometry3d& T_prev = odometry_.poses[keyframe_pose_index_.back()];
    const Eigen::Isometry3d T_i_j = T_prev.inverse() * T_world_body;
    graph_.AddNode(id, graph_.Pose(id - 1) * T_i_j);
    graph_.AddOdometryEdge(id - 1, id, T_i_j,
                           OdometryEdgeInformation(params_, T_i_j, keyframe_covariances_.back(), covariance_xi));
    if (!events_.empty()) dirty_ = true;
  }
  keyframe_pose_index_.push_back(odometry_.Size() - 1);
  keyframe_covariances_.push_back(covariance_xi);
  if (!loop_closer_) return;
  Keyframe keyframe;
  keyframe.id = id;
  keyframe.frame_index = static_cast<int>(out.diagnostics.index);
  keyframe.stamp_ns = out.diagnostics.stamp_ns;
  keyframe.T_world_body = T_world_body;
  const KeyframeScan& scan = store_.Latest();
  keyframe.points_body.reserve(scan.Size());
  for (std::size_t i = 0; i < scan.Size(); ++i) keyframe.points_body.push_back(scan.Point(i));
  Commit(loop_closer_->AddKeyframe(std::move(keyframe)));
}

std::vector<LoopEvent> MappingSession::Commit(const std::vector<LoopConstraint>& loops) {
  std::vector<LoopEvent> events;
  for (const LoopConstraint& loop : loops) {
    // Up in the query keyframe's body frame, from its odometry pose (the world frame is gravity-aligned).
    const std::size_t query_frame = keyframe_pose_index_.at(static_cast<std::size_t>(loop.query_keyframe));
    const Eigen::Vector3d up_query =
        odometry_.poses[query_frame].linear().transpose() * Eigen::Vector3d::UnitZ();
    const lie::Matrix6d information =
        LoopInformationWithTilt(loop.information, up_query, params_.pose_graph.loop_tilt_information_scale);
    graph_.AddLoopEdge(loop.match_keyframe, loop.query_keyframe, loop.T_match_query, information,
                       loop.hypothesis_id);
    LoopEvent event;
    event.hypothesis_id = loop.hypothesis_id;
    event.query_keyframe = loop.query_keyframe;
    event.match_keyframe = loop.match_keyframe;
    event.commit_frame = loop.commit_frame;
    event.query_frame = store_.frame_index(loop.query_keyframe);
    event.match_frame = store_.frame_index(loop.match_keyframe);
    event.T_match_query = loop.T_match_query;
    event.information = loop.information;
    events.push_back(event);
  }
  if (!events.empty()) {
    // Optimise on each commit (issue 6): the corrected poses are what a user sees mid-run.
    const auto t0 = std::chrono::steady_clock::now();
    events.back().optimisation = graph_.Optimize();
    graph_ms_ += MsSince(t0);
    dirty_ = false;
  }
  events_.insert(events_.end(), events.begin(), events.end());
  return events;
}

std::vector<LoopEvent> MappingSession::AddFrame(const LioFrameOutput& out) {
  if (!out.has_pose) return {};
  const Eigen::Isometry3d T_world_body = out.state.T_world_imu();
  odometry_.Add(out.diagnostics.stamp_ns, T_world_body);
  const std::size_t before = events_.size();
  if (selector_.IsKeyframe(T_world_body)) AddKeyframe(out, out.diagnostics.index);
  if (loop_closer_) {
    Commit(loop_closer_->OnFrame(static_cast<int>(out.diagnostics.index), T_world_body, EvidencePoints(out),
                                 out.diagnostics.stamp_ns));
  }
  return {events_.begin() + static_cast<std::ptrdiff_t>(before), events_.end()};
}

void MappingSession::Finish() {
  if (!dirty_) return;
  const auto t0 = std::chrono::steady_clock::now();
  graph_.Optimize();
  graph_ms_ += MsSince(t0);
  dirty_ = false;
}

Trajectory MappingSession::CorrectedTrajectory() const {
  if (events_.empty() || keyframe_pose_index_.empty()) return odometry_;
  Trajectory out;
  out.stamps_ns = odometry_.stamps_ns;
  out.poses = CorrectFramePoses(odometry_.poses, keyframe_pose_index_, graph_.PosesInIdOrder());
  return out;
}

AttributedCloud MappingSession::BuildGlobalMap(nlohmann::json* stats) const {
  GlobalMap map(params_.global_map,
                odometry_.Empty() ? std::nullopt : std::optional<TimeNs>(odometry_.stamps_ns[0]));
  map.Build(store_, graph_.PosesInIdOrder());
  if (stats != nullptr) {
    const GlobalMapStats s = map.stats();
    *stats = {{"keyframes", s.keyframes},
              {"input_points", s.input_points},
              {"points", s.voxels},
              {"dropped_points", s.dropped_points},
              {"voxel_size_m", s.voxel_size_m},
              {"requested_voxel_size_m", s.requested_voxel_size_m},
              {"coarsenings", s.coarsenings},
              {"accumulator_bytes", s.bytes},
              {"keyframe_store_bytes", store_.BytesUsed()},
              {"keyframe_store_spilled", store_.SpilledScans()},
              {"keyframe_store_spilled_bytes", store_.SpilledBytes()}};
  }
  return map.ToCloud();
}

namespace {

nlohmann::json ResidualJson(const MapResidual& r) {
  return {{"mean_m", r.mean_m}, {"median_m", r.median_m}, {"samples", r.samples}};
}

}  // namespace

// Median over the loop edges of the 1-sigma translation (m, root of the trace) and rotation (deg) their
// information claims, next to the odometry edges': how much the graph trusts each kind.
nlohmann::json MappingSession::EdgeSigmas() const {
  const auto sigmas = [](const lie::Matrix6d& information) {
    const lie::Matrix6d cov = information.inverse();
    return std::pair{std::sqrt(cov.topLeftCorner<3, 3>().trace()),
                     std::sqrt(cov.bottomRightCorner<3, 3>().trace()) * 180.0 / M_PI};
  };
  const auto medians = [&](const std::vector<lie::Matrix6d>& infos) {
    std::vector<double> t, r;
    for (const lie::Matrix6d& info : infos) {
      const auto [st, sr] = sigmas(info);
      t.push_back(st);
      r.push_back(sr);
    }
    if (t.empty()) return nlohmann::json();
    std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    return nlohmann::json{
        {"edges", t.size()}, {"median_sigma_m", t[t.size() / 2]}, {"median_sigma_deg", r[r.size() / 2]}};
  };
  std::vector<lie::Matrix6d> loop, odometry;
  for (const LoopEvent& e : events_) loop.push_back(e.information);
  for (const PoseGraphEdge& e : graph_.edges()) {
    if (!e.is_loop) odometry.push_back(e.information);
  }
  return {{"loop", medians(loop)}, {"odometry", medians(odometry)}};
}

std::optional<nlohmann::json> MappingSession::OdometryMapResidual() const {
  if (events_.empty()) return std::nullopt;
  std::vector<Eigen::Isometry3d> odometry_keyframe_poses;
  odometry_keyframe_poses.reserve(keyframe_pose_index_.size());
  for (const std::size_t index : keyframe_pose_index_)
    odometry_keyframe_poses.push_back(odometry_.poses[index]);
  GlobalMap map(params_.global_map,
                odometry_.Empty() ? std::nullopt : std::optional<TimeNs>(odometry_.stamps_ns[0]));
  map.Build(store_, odometry_keyframe_poses);
  return ResidualJson(ComputeMapResidual(map.ToCloud()));
}

FinalMaps MappingSession::BuildFinalMaps() const {
  FinalMaps out;
  std::optional<nlohmann::json> before_loops;
  nlohmann::json after_loops;
  const auto corrected = [&] {
    out.map = BuildGlobalMap(&out.stats);
    after_loops = ResidualJson(ComputeMapResidual(out.map));
  };
  if (store_.SpilledScans() == 0) {
    // Measured on a 70 s HDL-32E campus drive (227 keyframes, 1.8 M map points, --threads 2): 2.4 s and
    // 1.9 s one after the other, 39 instead of 35 frames/s for the run, +210 MB peak. Both tasks only
    // read the keyframe store.
    tbb::parallel_invoke([&] { before_loops = OdometryMapResidual(); }, corrected);
  } else {
    before_loops = OdometryMapResidual();
    corrected();
  }
  out.map_quality["metric"] = "point-to-plane residual (RMS distance of k-neighbourhoods to their plane)";
  out.map_quality["after_loops"] = after_loops;
  out.map_quality["loop_edges"] = events_.size();
  out.map_quality["before_loops"] = before_loops ? *before_loops : after_loops;  // no correction: one map
  return out;
}

nlohmann::json MappingSession::Summary() const {
  nlohmann::json j;
  j["mode"] = std::string(Spelling(params_.loop.hypotheses.mode));
  j["descriptor"] = std::string(Spelling(params_.loop.place_recognition.descriptor));
  j["keyframes"] = store_.Size();
  j["loop_edges"] = events_.size();
  j["pose_graph_ms_total"] = graph_ms_;
  j["edge_sigma"] = EdgeSigmas();
  if (loop_closer_) {
    const LoopCloserStats s = loop_closer_->Stats();
    j["candidates_logged"] = loop_closer_->Records().size();
    j["verifications"] = s.verifications;
    j["verification_failures"] = s.verification_failures;
    j["odometry_gated"] = s.odometry_gated;
    j["hypotheses"] = {{"created", s.hypotheses}, {"committed", s.committed}, {"rejected", s.rejected},
                       {"pruned", s.pruned},      {"expired", s.expired},     {"pending", s.pending}};
    j["mean_active_hypotheses"] = s.mean_active_hypotheses;
    j["mean_frames_to_commit"] = s.mean_frames_to_commit;
    j["mean_seconds_to_commit"] = s.mean_seconds_to_commit;
    j["ms_per_frame"] = {{"on_frame_mean", s.mean_on_frame_ms},
                         {"on_frame_max", s.max_on_frame_ms},
                         {"add_keyframe_mean", s.mean_add_keyframe_ms},
                         {"add_keyframe_max", s.max_add_keyframe_ms}};
    j["loop_cloud_bytes"] = s.cloud_bytes;
  }
  return j;
}

}  // namespace pgff

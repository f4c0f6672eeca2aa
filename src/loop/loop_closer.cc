#include "pgff/loop/loop_closer.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "pgff/common/error.h"
#include "pgff/loop/evidence.h"
#include "pgff/loop/verification.h"

namespace pgff {

namespace {

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

double AngleDeg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi;
}

}  // namespace

LoopCloser::LoopCloser(LoopCloserParams params)
    : params_(std::move(params)),
      recognizer_(params_.place_recognition, params_.scan_context, params_.std_descriptor),
      manager_(params_.hypotheses) {
  ValidationErrors errors = params_.scan_context.Validate();
  AppendWithPrefix(errors, params_.verification.Validate(), "loop_verification");
  PGFF_CHECK(errors.empty(), "invalid loop parameters: {}", errors.front());
}

LoopCloser::~LoopCloser() = default;

const LoopCloser::StoredKeyframe& LoopCloser::Stored(int keyframe_id) const {
  const auto it = keyframe_index_.find(keyframe_id);
  PGFF_CHECK(it != keyframe_index_.end(), "unknown keyframe {}", keyframe_id);
  return keyframes_[it->second];
}

std::shared_ptr<const LoopCloser::Submap> LoopCloser::CachedSubmap(int match_keyframe) {
  const auto it = submaps_.find(match_keyframe);
  if (it != submaps_.end()) return it->second;
  auto submap = std::make_shared<const Submap>(BuildSubmap(match_keyframe));
  // Successive query keyframes of one revisit match neighbouring keyframes: a few recent submaps suffice.
  constexpr std::size_t kCachedSubmaps = 16;
  if (submap_order_.size() >= kCachedSubmaps) {
    submaps_.erase(submap_order_.front());
    submap_order_.pop_front();
  }
  submaps_[match_keyframe] = submap;
  submap_order_.push_back(match_keyframe);
  return submap;
}

LoopCloser::Submap LoopCloser::BuildSubmap(int match_keyframe) const {
  const std::size_t centre = keyframe_index_.at(match_keyframe);
  const std::size_t radius = static_cast<std::size_t>(params_.verification.submap_radius_keyframes);
  const std::size_t first = centre >= radius ? centre - radius : 0;
  const std::size_t last = std::min(keyframes_.size() - 1, centre + radius);
  const Eigen::Isometry3d T_match_world = keyframes_[centre].keyframe.T_world_body.inverse();
  std::vector<Eigen::Vector3f> points_match;
  Submap submap;
  for (std::size_t i = first; i <= last; ++i) {
    const Eigen::Isometry3d T_match_k = T_match_world * keyframes_[i].keyframe.T_world_body;
    const Eigen::Isometry3f T_match_k_f = T_match_k.cast<float>();
    for (const Eigen::Vector3f& p : keyframes_[i].points_voxel) points_match.push_back(T_match_k_f * p);
    submap.origins_match.push_back(T_match_k.translation());
  }
  // Normals on the whole submap (not per keyframe): a surface seen by several keyframes gets one fit over
  // all of its points, which kept the loop edges' rotation error at main's level (per-keyframe normals
  // merged doubled it on the campus).
  submap.cloud = PrepareRegistrationCloud(points_match, params_.verification);
  return submap;
}

std::vector<LoopConstraint> LoopCloser::AddKeyframe(Keyframe keyframe) {
  const auto start = std::chrono::steady_clock::now();
  PGFF_CHECK(keyframes_.empty() || keyframe.id > keyframes_.back().keyframe.id, "keyframe ids must increase");
  StoredKeyframe stored{std::move(keyframe), Eigen::Matrix3d::Identity(), 0.0, {}};
  stored.R_G_body = GravityAlignedRotation(stored.keyframe.T_world_body.rotation());
  if (!keyframes_.empty()) {
    const StoredKeyframe& previous = keyframes_.back();
    stored.path_m = previous.path_m + (stored.keyframe.T_world_body.translation() -
                                       previous.keyframe.T_world_body.translation()).norm();
  }
  keyframe_index_[stored.keyframe.id] = keyframes_.size();
  keyframes_.push_back(std::move(stored));
  ++counts_.keyframes;
  if (params_.hypotheses.mode == LoopMode::kOff) {
    keyframes_.back().keyframe.points_body = {};  // never needed: keep the pose only
    return {};
  }

  StoredKeyframe& query = keyframes_.back();
  const std::vector<ScanContextCandidate> candidates = recognizer_.QueryAndAdd(
      query.keyframe.id, query.keyframe.points_body, query.R_G_body, query.keyframe.T_world_body);
  // Only the registration voxels are kept (the graph's KeyframeStore holds the keyframe scans).
  query.points_voxel = VoxelDownsampleForRegistration(query.keyframe.points_body, params_.verification);
  query.keyframe.points_body = {};
  query_cloud_.reset();  // this keyframe's registration cloud, made by its first verification
  std::vector<LoopConstraint> out = ProcessCandidates(query, candidates);
  query_cloud_.reset();

  const double ms = MillisecondsSince(start);
  sum_add_keyframe_ms_ += ms;
  counts_.max_add_keyframe_ms = std::max(counts_.max_add_keyframe_ms, ms);
  return out;
}

std::vector<LoopConstraint> LoopCloser::ProcessCandidates(
    const StoredKeyframe& query, const std::vector<ScanContextCandidate>& candidates) {
  std::vector<LoopConstraint> out;
  const double tau_init = recognizer_.TauInit();
  if (!candidates.empty() && candidates.front().similarity < tau_init) {
    ++counts_.candidates_below_tau_init;
  }
  int verified = 0;
  for (const ScanContextCandidate& c : candidates) {
    if (c.similarity < tau_init || verified >= params_.verification.max_verifications)
      break;
    LoopCandidateRecord record = MakeRecord(query, c);
    record.reason = CoveredBy(query, c.match_keyframe);
    if (!record.reason.empty()) ++counts_.duplicates;
    if (record.reason.empty()) {
      record.reason = OdometryGate(query, c.match_keyframe, nullptr);
      if (!record.reason.empty()) ++counts_.odometry_gated;
    }
    if (!record.reason.empty()) {
      record.status = "rejected";
    } else {
      ++verified;
      VerifyAndCreate(query, c, record, out);
    }
    records_.push_back(record);
  }
  return out;
}

LoopCandidateRecord LoopCloser::MakeRecord(const StoredKeyframe& query,
                                           const ScanContextCandidate& candidate) {
  const StoredKeyframe& match = Stored(candidate.match_keyframe);
  LoopCandidateRecord record;
  record.id = next_id_++;
  record.query_keyframe = query.keyframe.id;
  record.match_keyframe = match.keyframe.id;
  record.query_frame = query.keyframe.frame_index;
  record.match_frame = match.keyframe.frame_index;
  record.created_frame = query.keyframe.frame_index;
  record.descriptor_score = candidate.similarity;
  record.yaw_guess_rad = candidate.yaw_rad;
  return record;
}

void LoopCloser::VerifyAndCreate(const StoredKeyframe& query, const ScanContextCandidate& candidate,
                                 LoopCandidateRecord& record, std::vector<LoopConstraint>& out) {
  const StoredKeyframe& match = Stored(candidate.match_keyframe);
  // Scan Context works in the gravity-aligned frames: T_match_query = R_G_match^T Rz(yaw) R_G_query.
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.linear() = match.R_G_body.transpose() *
                   Eigen::AngleAxisd(candidate.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                   query.R_G_body;
  if (candidate.T_match_query_guess) guess = *candidate.T_match_query_guess;  // STD: the whole pose
  const std::shared_ptr<const Submap> submap = CachedSubmap(match.keyframe.id);
  if (!query_cloud_) query_cloud_ = PrepareRegistrationCloud(query.points_voxel, params_.verification);
  const VerificationResult v = VerifyPrepared(*query_cloud_, submap->cloud, guess, params_.verification);
  ++counts_.verifications;
  record.fitness = v.fitness;
  record.rmse_m = v.inlier_rmse_m;
  if (!v.passed) {
    ++counts_.verification_failures;
    record.status = "unverified";
    record.reason = v.reason;
    return;
  }
  record.reason = OdometryGate(query, match.keyframe.id, &v.T_match_query);
  if (!record.reason.empty()) {
    ++counts_.odometry_gated;
    record.status = "rejected";
    return;
  }
  CreateHypothesis(query, record, v.T_match_query, v.information, *submap, out);
}

std::string LoopCloser::OdometryGate(const StoredKeyframe& query, int match_keyframe,
                                     const Eigen::Isometry3d* T_match_query) const {
  const LoopVerificationParams& p = params_.verification;
  if (p.odometry_gate_fraction <= 0.0) return {};
  const StoredKeyframe& match = Stored(match_keyframe);
  const double allowed_m = std::max(p.odometry_gate_min_m, p.odometry_gate_fraction * (query.path_m - match.path_m));
  const Eigen::Isometry3d T_odom = match.keyframe.T_world_body.inverse() * query.keyframe.T_world_body;
  if (T_match_query == nullptr) {
    const double apart_m = T_odom.translation().norm();
    if (apart_m <= allowed_m + p.odometry_gate_place_radius_m) return {};
    return fmt::format("odometry gate: keyframes {:.1f} m apart by odometry (allowed {:.1f} m + {:.1f} m)", apart_m,
                       allowed_m, p.odometry_gate_place_radius_m);
  }
  const Eigen::Isometry3d correction = T_odom.inverse() * *T_match_query;
  const double moved_m = correction.translation().norm();
  if (moved_m > allowed_m) {
    return fmt::format("odometry gate: the loop moves the query {:.1f} m from its odometry pose (allowed {:.1f} m)",
                       moved_m, allowed_m);
  }
  const double turned_deg = Eigen::AngleAxisd(correction.linear()).angle() * 180.0 / std::numbers::pi;
  const double allowed_deg =
      std::max(p.odometry_gate_min_deg, p.odometry_gate_deg_per_100m * (query.path_m - match.path_m) / 100.0);
  if (turned_deg <= allowed_deg) return {};
  return fmt::format("odometry gate: the loop turns the query {:.1f} deg from its odometry pose (allowed {:.1f} deg)",
                     turned_deg, allowed_deg);
}

Eigen::Isometry3d LoopCloser::PlaceUnder(const Hypothesis& h, const Eigen::Isometry3d& T_world_body) const {
  // h's correction from the current odometry frame into the old map: T_world_match T_rel T_world_query^-1.
  return Stored(h.match_keyframe).keyframe.T_world_body * h.T_match_query *
         Stored(h.query_keyframe).keyframe.T_world_body.inverse() * T_world_body;
}

std::string LoopCloser::CoveredBy(const StoredKeyframe& query, int match_keyframe) const {
  const Eigen::Vector3d p_match = Stored(match_keyframe).keyframe.T_world_body.translation();
  for (int id : manager_.ActiveIds()) {
    const Eigen::Vector3d placed = PlaceUnder(manager_.Get(id), query.keyframe.T_world_body).translation();
    const double distance = (placed - p_match).norm();
    if (distance < params_.hypotheses.skip_verification_distance_m) {
      return fmt::format("covered by hypothesis {} (query placed {:.2f} m from the match)", id, distance);
    }
  }
  return "";
}

std::string LoopCloser::DuplicateOf(const StoredKeyframe& query, int match_keyframe,
                                    const Eigen::Isometry3d& T_match_query) const {
  const Eigen::Isometry3d placed = Stored(match_keyframe).keyframe.T_world_body * T_match_query;
  // Rivals: the active hypotheses, and loops already committed for this very keyframe (immediate mode), so
  // one place seen from one keyframe gives one edge in either mode.
  std::vector<int> rivals = manager_.ActiveIds();
  for (const LoopConstraint& c : committed_) {
    if (c.query_keyframe == query.keyframe.id) rivals.push_back(c.hypothesis_id);
  }
  for (int id : rivals) {
    const Eigen::Isometry3d other = PlaceUnder(manager_.Get(id), query.keyframe.T_world_body);
    const double distance = (other.translation() - placed.translation()).norm();
    const double angle = AngleDeg(other.rotation().transpose() * placed.rotation());
    if (distance < params_.hypotheses.duplicate_distance_m &&
        angle < params_.hypotheses.duplicate_angle_deg) {
      return fmt::format("duplicate of hypothesis {} ({:.2f} m / {:.1f} deg)", id, distance, angle);
    }
  }
  return "";
}

void LoopCloser::CreateHypothesis(const StoredKeyframe& query, LoopCandidateRecord& record,
                                  const Eigen::Isometry3d& T_match_query, const lie::Matrix6d& information,
                                  const Submap& submap, std::vector<LoopConstraint>& out) {
  record.reason = DuplicateOf(query, record.match_keyframe, T_match_query);
  if (!record.reason.empty()) {
    ++counts_.duplicates;
    record.status = "rejected";
    return;
  }
  record.has_hypothesis = true;
  ++counts_.hypotheses;
  information_[record.id] = information;
  // Odometry prior (params.h): how far the closure moves the query from its odometry pose.
  const StoredKeyframe& match = Stored(record.match_keyframe);
  const Eigen::Isometry3d T_odom = match.keyframe.T_world_body.inverse() * query.keyframe.T_world_body;
  const double correction_m = (T_odom.inverse() * T_match_query).translation().norm();
  const double prior = HypothesisPrior(record.descriptor_score, record.fitness, params_.hypotheses) *
                       OdometryPriorFactor(correction_m, query.path_m - match.path_m, params_.hypotheses);
  const Hypothesis& h = manager_.Add(record.id, query.keyframe.frame_index, record.query_keyframe,
                                     record.match_keyframe, T_match_query, prior);
  if (h.status == HypothesisStatus::kCommitted) {
    committed_.push_back(MakeConstraint(h.id, query.keyframe.frame_index));
    out.push_back(committed_.back());
    return;
  }
  if (h.status == HypothesisStatus::kPending) {
    regions_[h.id] =
        std::make_unique<RegionMap>(submap.cloud.fine.points, submap.origins_match,
                                    params_.verification.voxel_size_m, params_.verification.normal_radius_m);
  }
  DropResolvedRegions();  // a full set may have pruned another hypothesis (or this one)
}

LoopConstraint LoopCloser::MakeConstraint(int hypothesis_id, int commit_frame) const {
  const Hypothesis& h = manager_.Get(hypothesis_id);
  return LoopConstraint{.query_keyframe = h.query_keyframe,
                        .match_keyframe = h.match_keyframe,
                        .T_match_query = h.T_match_query,
                        .information = information_.at(hypothesis_id),
                        .hypothesis_id = hypothesis_id,
                        .commit_frame = commit_frame};
}

std::vector<LoopConstraint> LoopCloser::OnFrame(int frame_index, const Eigen::Isometry3d& T_world_body,
                                                const std::vector<Eigen::Vector3f>& points_body,
                                                TimeNs stamp_ns) {
  const auto start = std::chrono::steady_clock::now();
  ++counts_.frames;
  std::vector<LoopConstraint> out;
  sum_active_ += static_cast<double>(manager_.ActiveIds().size());
  if (!manager_.ActiveIds().empty()) {
    std::map<int, double> log_likelihoods;
    for (int id : manager_.ActiveIds()) {
      const Hypothesis& h = manager_.Get(id);
      if (h.created_frame >= frame_index) continue;
      // Eq 21 projection: T_match_cur = T_match_query T_world_query^-1 T_world_cur (evidence.h).
      const Eigen::Isometry3d T_match_cur =
          h.T_match_query * Stored(h.query_keyframe).keyframe.T_world_body.inverse() * T_world_body;
      log_likelihoods[id] = ComputeEvidence(*regions_.at(id), points_body, T_match_cur, params_.hypotheses)
                                .log_likelihood_ratio;
    }
    // The null's log-likelihood is 0: the values above are log ratios against h_0 (evidence.h).
    Finish(manager_.Update(frame_index, log_likelihoods, 0.0), frame_index, stamp_ns, out);
  }
  const double ms = MillisecondsSince(start);
  sum_on_frame_ms_ += ms;
  counts_.max_on_frame_ms = std::max(counts_.max_on_frame_ms, ms);
  return out;
}

void LoopCloser::Finish(const HypothesisManager::Decisions& decisions, int frame_index, TimeNs stamp_ns,
                        std::vector<LoopConstraint>& out) {
  for (int id : decisions.committed) {
    committed_.push_back(MakeConstraint(id, frame_index));
    out.push_back(committed_.back());
    const Hypothesis& h = manager_.Get(id);
    sum_frames_to_commit_ += frame_index - h.created_frame;
    ++deferred_commits_;
    if (stamp_ns >= 0) {
      sum_seconds_to_commit_ += NsToSeconds(stamp_ns - Stored(h.query_keyframe).keyframe.stamp_ns);
      ++timed_commits_;
    }
  }
  DropResolvedRegions();
}

void LoopCloser::DropResolvedRegions() {
  std::erase_if(regions_, [&](const auto& entry) {
    return manager_.Get(entry.first).status != HypothesisStatus::kPending;
  });
}

}  // namespace pgff

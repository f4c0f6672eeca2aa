#include "pgff/merge/cross_session.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <numbers>

#include "pgff/loop/scan_context.h"
#include "pgff/loop/verification.h"

namespace pgff::merge {

namespace {

struct SessionKeyframes {
  std::vector<std::vector<Eigen::Vector3f>> points_body;
  std::vector<Eigen::Isometry3d> T_world_body;
  std::vector<Eigen::Matrix3d> R_G_body;
};

SessionKeyframes MakeKeyframes(const MergeSession& s) {
  SessionKeyframes out;
  out.points_body.resize(s.scans.size());
  for (std::size_t k = 0; k < s.scans.size(); ++k) {
    out.points_body[k].reserve(s.scans[k].Size());
    for (std::size_t i = 0; i < s.scans[k].Size(); ++i) out.points_body[k].push_back(s.scans[k].Point(i));
    out.T_world_body.push_back(s.KeyframePose(k));
    out.R_G_body.push_back(GravityAlignedRotation(s.KeyframePose(k).linear()));
  }
  return out;
}

ScanContextDescriptor Describe(const std::vector<Eigen::Vector3f>& points_body, const Eigen::Matrix3d& R_G_body,
                               const ScanContextParams& params) {
  const Eigen::Matrix3f R = R_G_body.cast<float>();
  std::vector<Eigen::Vector3f> points_G;
  points_G.reserve(points_body.size());
  for (const Eigen::Vector3f& p : points_body) points_G.push_back(R * p);
  return ComputeScanContext(points_G, params);
}

// The keyframes centre +- radius of a session in keyframe centre's body frame (LoopCloser::BuildSubmap).
std::vector<Eigen::Vector3f> SubmapPoints(const SessionKeyframes& s, std::size_t centre, int radius_keyframes) {
  const std::size_t radius = static_cast<std::size_t>(std::max(0, radius_keyframes));
  const std::size_t first = centre >= radius ? centre - radius : 0;
  const std::size_t last = std::min(s.points_body.size() - 1, centre + radius);
  std::vector<Eigen::Vector3f> points_match;
  for (std::size_t i = first; i <= last; ++i) {
    const Eigen::Isometry3f T_match_k = (s.T_world_body[centre].inverse() * s.T_world_body[i]).cast<float>();
    for (const Eigen::Vector3f& p : s.points_body[i]) points_match.push_back(T_match_k * p);
  }
  return points_match;
}

// Scan Context works in the gravity-aligned frames: T_match_query = R_G_match^T Rz(yaw) R_G_query.
Eigen::Isometry3d ScanContextGuess(const Eigen::Matrix3d& R_G_match, const Eigen::Matrix3d& R_G_query,
                                   double yaw_rad) {
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.linear() =
      R_G_match.transpose() * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_G_query;
  return guess;
}

double AngleDeg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi;
}

bool Agree(const InterSessionLoop& x, const InterSessionLoop& y, const MergeParams& p) {
  const Eigen::Isometry3d d = x.T_worldA_worldB.inverse() * y.T_worldA_worldB;
  return d.translation().norm() < p.consistency_m && AngleDeg(d.linear()) < p.consistency_deg;
}

// The loop with the most agreeing loops (the first of equals) among those with `eligible` set.
int MostSupported(const std::vector<InterSessionLoop>& loops, const std::vector<bool>& eligible,
                  const MergeParams& p, int* support) {
  int best = -1;
  *support = 0;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    if (!eligible[i]) continue;
    int n = 0;
    for (std::size_t j = 0; j < loops.size(); ++j) n += eligible[j] && Agree(loops[i], loops[j], p);
    if (n > *support) {
      *support = n;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

std::vector<InterSessionLoop> FindInterSessionLoops(const MergeSession& a, int ia, const MergeSession& b, int ib,
                                                    const LoopCloserParams& params, PairMatchStats* stats) {
  PairMatchStats counts;
  const SessionKeyframes ka = MakeKeyframes(a), kb = MakeKeyframes(b);
  ScanContextDatabase database(params.scan_context);
  for (std::size_t k = 0; k < ka.points_body.size(); ++k) {
    database.Add(static_cast<int>(k), Describe(ka.points_body[k], ka.R_G_body[k], params.scan_context));
  }
  std::vector<InterSessionLoop> loops;
  // Every keyframe of A is a candidate: no "recent keyframes" exist across sessions.
  const int all_keyframes = std::numeric_limits<int>::max();
  for (std::size_t q = 0; q < kb.points_body.size(); ++q) {
    ++counts.queries;
    const ScanContextDescriptor descriptor = Describe(kb.points_body[q], kb.R_G_body[q], params.scan_context);
    int verified_here = 0;
    for (const ScanContextCandidate& c : database.Query(descriptor, all_keyframes)) {
      if (c.similarity < params.scan_context.tau_init || verified_here >= params.verification.max_verifications) break;
      ++counts.candidates;
      ++verified_here;
      const std::size_t m = static_cast<std::size_t>(c.match_keyframe);
      const VerificationResult v =
          VerifyCandidate(kb.points_body[q], SubmapPoints(ka, m, params.verification.submap_radius_keyframes),
                          ScanContextGuess(ka.R_G_body[m], kb.R_G_body[q], c.yaw_rad), params.verification);
      ++counts.verifications;
      if (!v.passed) continue;
      ++counts.verified;
      InterSessionLoop loop;
      loop.session_a = ia;
      loop.session_b = ib;
      loop.keyframe_a = c.match_keyframe;
      loop.keyframe_b = static_cast<int>(q);
      loop.descriptor_score = c.similarity;
      loop.fitness = v.fitness;
      loop.rmse_m = v.inlier_rmse_m;
      loop.T_a_b = v.T_match_query;
      loop.information = v.information;
      loop.T_worldA_worldB = ka.T_world_body[m] * v.T_match_query * kb.T_world_body[q].inverse();
      loops.push_back(loop);
    }
  }
  if (stats != nullptr) *stats = counts;
  return loops;
}

int SelectConsistentLoops(std::vector<InterSessionLoop>& loops, const MergeParams& p) {
  std::vector<bool> eligible(loops.size(), true);
  for (std::size_t i = 0; i < loops.size(); ++i) {
    int n = 0;
    for (const InterSessionLoop& other : loops) n += Agree(loops[i], other, p);
    loops[i].support = n;
  }
  int best_support = 0;
  const int best = MostSupported(loops, eligible, p, &best_support);
  if (best < 0) return 0;
  for (std::size_t i = 0; i < loops.size(); ++i) eligible[i] = !Agree(loops[best], loops[i], p);
  int rival_support = 0;
  MostSupported(loops, eligible, p, &rival_support);
  std::string reason;
  if (best_support < p.min_consistent_loops) {
    reason = fmt::format("only {} loops agree on one alignment (needed {})", best_support, p.min_consistent_loops);
  } else if (best_support < p.ambiguity_ratio * rival_support) {
    reason = fmt::format("ambiguous: {} loops agree on one alignment, {} on another", best_support, rival_support);
  }
  int accepted = 0;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const bool agrees = Agree(loops[best], loops[i], p);
    loops[i].accepted = reason.empty() && agrees;
    accepted += loops[i].accepted;
    if (!loops[i].accepted) {
      loops[i].reason = !reason.empty() ? reason
                                        : fmt::format("disagrees with the alignment {} loops support", best_support);
    }
  }
  return accepted;
}

}  // namespace pgff::merge

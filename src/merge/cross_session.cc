#include "pgff/merge/cross_session.h"

#include <algorithm>
#include <limits>
#include <tuple>

#include "pgff/loop/verification.h"

namespace pgff::merge {

namespace {

// Scan Context works in the gravity-aligned frames: T_match_query = R_G_match^T Rz(yaw) R_G_query
// (LoopCloser::VerifyAndCreate).
Eigen::Isometry3d ScanContextGuess(const Eigen::Matrix3d& R_G_match, const Eigen::Matrix3d& R_G_query,
                                   double yaw_rad) {
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.linear() =
      R_G_match.transpose() * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_G_query;
  return guess;
}

// The candidates of one query keyframe worth a registration (MergeParams), best first.
void ChooseForQuery(const std::vector<ScanContextCandidate>& found, int keyframe_b, double tau_init,
                    const MergeParams& p, std::vector<PairCandidate>& out, PairMatchStats& stats) {
  int taken = 0;
  for (const ScanContextCandidate& c : found) {
    if (c.similarity < tau_init) break;  // sorted, best first
    ++stats.candidates;
    if (c.similarity < found.front().similarity - p.descriptor_margin) {
      ++stats.skipped_margin;
    } else if (taken >= p.max_verifications_per_query) {
      ++stats.skipped_query_cap;
    } else {
      out.push_back({c.match_keyframe, keyframe_b, taken, c.similarity, c.yaw_rad});
      ++taken;
    }
  }
}

}  // namespace

ValidationErrors MergeParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, min_consistent_loops, 1, 100000, "min_consistent_loops");
  RequirePositive(e, consistency_m, "consistency_m");
  RequirePositive(e, consistency_deg, "consistency_deg");
  Require(e, ambiguity_ratio >= 1.0, "ambiguity_ratio", fmt::format("must be >= 1 (got {})", ambiguity_ratio));
  RequireInRange(e, max_verifications_per_query, 1, 1000, "max_verifications_per_query");
  RequireInRange(e, descriptor_margin, 0.0, 1.0, "descriptor_margin");
  RequireInRange(e, max_verifications_per_pair, 0, 1000000, "max_verifications_per_pair");
  RequireInRange(e, refine_voxel_m, 0.0, 10.0, "refine_voxel_m");
  RequireInRange(e, refine_submap_radius_keyframes, 0, 1000, "refine_submap_radius_keyframes");
  RequirePositive(e, refine_correspondence_m, "refine_correspondence_m");
  RequirePositive(e, refine_normal_radius_m, "refine_normal_radius_m");
  return e;
}

std::vector<PairCandidate> ChoosePairCandidates(const SessionIndex& a, const SessionIndex& b,
                                                const LoopCloserParams& loop, const MergeParams& params,
                                                PairMatchStats& stats) {
  std::vector<PairCandidate> chosen;
  // Every keyframe of A is a candidate: no "recent keyframes" exist across sessions.
  const int all_keyframes = std::numeric_limits<int>::max();
  for (std::size_t q = 0; q < b.Size(); ++q) {
    ++stats.queries;
    ChooseForQuery(a.Database().Query(b.Descriptor(q), all_keyframes), static_cast<int>(q),
                   loop.scan_context.tau_init, params, chosen, stats);
  }
  std::stable_sort(chosen.begin(), chosen.end(), [](const PairCandidate& x, const PairCandidate& y) {
    return std::tie(x.rank, y.similarity, x.keyframe_b, x.keyframe_a) <
           std::tie(y.rank, x.similarity, y.keyframe_b, y.keyframe_a);
  });
  const std::size_t cap = static_cast<std::size_t>(params.max_verifications_per_pair);
  if (cap > 0 && chosen.size() > cap) {
    stats.skipped_pair_cap += static_cast<int>(chosen.size() - cap);
    chosen.resize(cap);
  }
  return chosen;
}

std::vector<InterSessionLoop> FindInterSessionLoops(SessionIndex& a, int ia, SessionIndex& b, int ib,
                                                    const LoopCloserParams& loop, const MergeParams& params,
                                                    PairMatchStats& stats) {
  stats.session_a = ia;
  stats.session_b = ib;
  std::vector<InterSessionLoop> loops;
  for (const PairCandidate& c : ChoosePairCandidates(a, b, loop, params, stats)) {
    const std::size_t m = static_cast<std::size_t>(c.keyframe_a), q = static_cast<std::size_t>(c.keyframe_b);
    const VerificationResult v = VerifyPrepared(b.QueryCloud(q), a.SubmapCloud(m),
                                                ScanContextGuess(a.R_G_body(m), b.R_G_body(q), c.yaw_rad),
                                                loop.verification);
    ++stats.verifications;
    if (!v.passed) continue;
    ++stats.verified;
    InterSessionLoop l;
    l.session_a = ia;
    l.session_b = ib;
    l.keyframe_a = c.keyframe_a;
    l.keyframe_b = c.keyframe_b;
    l.descriptor_score = c.similarity;
    l.fitness = v.fitness;
    l.rmse_m = v.inlier_rmse_m;
    l.T_a_b = v.T_match_query;
    l.information = v.information;
    l.T_worldA_worldB = a.T_world_body(m) * v.T_match_query * b.T_world_body(q).inverse();
    loops.push_back(l);
  }
  return loops;
}

LoopVerificationParams RefinementRegistration(const LoopVerificationParams& verification,
                                              const MergeParams& p) {
  LoopVerificationParams r = verification;
  r.method = RegistrationMethod::kIcp;
  r.voxel_size_m = p.refine_voxel_m > 0.0 ? p.refine_voxel_m : verification.voxel_size_m;
  r.normal_radius_m = p.refine_normal_radius_m;
  r.submap_radius_keyframes = p.refine_submap_radius_keyframes;
  r.max_correspondence_m = p.refine_correspondence_m;
  return r;
}

int RefineAcceptedLoops(SessionIndex& a, SessionIndex& b, std::vector<InterSessionLoop>& loops,
                        const LoopVerificationParams& verification, const MergeParams& params) {
  if (params.refine_voxel_m <= 0.0) return 0;
  const LoopVerificationParams refinement = RefinementRegistration(verification, params);
  int refined = 0;
  for (InterSessionLoop& l : loops) {
    if (!l.accepted) continue;
    const std::size_t m = static_cast<std::size_t>(l.keyframe_a), q = static_cast<std::size_t>(l.keyframe_b);
    // The verified transform is within centimetres: no coarse stage.
    const VerificationResult v =
        RefinePrepared(b.RefinementCloud(q), a.RefinementCloud(m), l.T_a_b, refinement);
    if (!v.passed) continue;
    l.T_a_b = v.T_match_query;
    l.T_worldA_worldB = a.T_world_body(m) * l.T_a_b * b.T_world_body(q).inverse();
    ++refined;
  }
  return refined;
}

}  // namespace pgff::merge

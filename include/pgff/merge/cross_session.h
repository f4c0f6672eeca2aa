// Place recognition between two sessions (issue 24): every keyframe of session B against the keyframes of
// session A with the run's Scan Context descriptors and GICP verification (loop_closer.h), then the
// evidence that replaces the odometry gate. Across sessions there is no shared odometry, so a verified
// match can only be judged by the other matches: each implies an alignment T_worldA_worldB, and the loops
// of a pair are kept only when enough of them agree on one alignment and no other alignment has
// comparable support (the campus world is aliased: identical blocks give verified but wrong matches,
// scattered over many alignments).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pgff/lie/se3.h"
#include "pgff/loop/loop_closer.h"
#include "pgff/merge/session.h"

namespace pgff::merge {

struct MergeParams {
  int min_consistent_loops = 3;    ///< verified loops agreeing on one alignment needed to connect a pair
  double consistency_m = 1.0;      ///< two loops agree when their alignments differ by less than this ...
  double consistency_deg = 2.0;    ///< ... and this
  /// The best alignment needs this many times the support of any other. Measured: a lidar-only session
  /// starting 12 s into a campus route had 65 loops on the true alignment and 35 on a 180-degree alias.
  double ambiguity_ratio = 1.5;
};

struct InterSessionLoop {
  int session_a = -1, session_b = -1;    ///< a: the matched (database) session, b: the query session
  int keyframe_a = -1, keyframe_b = -1;  ///< keyframe numbers within each session
  double descriptor_score = 0.0;         ///< Scan Context similarity in [0, 1]
  double fitness = 0.0, rmse_m = 0.0;    ///< verification
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  ///< keyframe b's body in keyframe a's body
  lie::Matrix6d information = lie::Matrix6d::Zero();        ///< of T_a_b (VerificationResult)
  Eigen::Isometry3d T_worldA_worldB = Eigen::Isometry3d::Identity();  ///< the alignment it implies
  int support = 0;        ///< loops of the pair agreeing with this one (itself included)
  bool accepted = false;  ///< kept as a pose-graph edge
  std::string reason;     ///< why not, when not accepted
};

struct PairMatchStats {
  int queries = 0, candidates = 0, verifications = 0, verified = 0, accepted = 0;
};

/// Candidates and verified loops of session b against session a (indices ia, ib into the session list).
/// Only verified loops are returned; stats (when given) counts what was tried.
std::vector<InterSessionLoop> FindInterSessionLoops(const MergeSession& a, int ia, const MergeSession& b, int ib,
                                                    const LoopCloserParams& params, PairMatchStats* stats = nullptr);

/// Marks the loops of one pair accepted or not (MergeParams, header comment); returns how many were.
int SelectConsistentLoops(std::vector<InterSessionLoop>& loops, const MergeParams& params);

}  // namespace pgff::merge

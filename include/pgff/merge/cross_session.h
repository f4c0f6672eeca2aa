// Place recognition between two sessions (issue 24): the keyframes of session B queried against session
// A's Scan Context database (the run's descriptor and GICP verification, loop_closer.h), then the
// evidence that replaces the odometry gate. Across sessions there is no shared odometry, so a verified
// match can only be judged by the other matches: each implies an alignment T_worldA_worldB, and the loops
// of a pair are kept only when enough of them agree on one alignment and no other alignment has
// comparable support (the campus world is aliased: identical blocks give verified but wrong matches,
// scattered over many alignments).
//
// Cost: verification (GICP) is nearly all of a merge's time, so candidates are chosen before any is
// verified: per query keyframe at most max_verifications_per_query, only those within descriptor_margin
// of its best similarity; per pair at most max_verifications_per_pair of those, taken rank by rank (every
// query's best, then every query's second, ...; most similar first within a rank). Taking the pair's most
// similar candidates instead let one stretch of look-alike places fill the cap: on the campus, a session
// starting 12 m into another's route had its true alignment and a one-block alias tie at 30 loops each
// (60 registrations), where by rank the true one wins. The registration inputs come from SessionIndex
// (prepared once per merge, not once per pair or candidate).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pgff/common/params.h"
#include "pgff/lie/se3.h"
#include "pgff/loop/loop_closer.h"
#include "pgff/merge/session_index.h"

namespace pgff::merge {

struct MergeParams {
  int min_consistent_loops = 3;    ///< verified loops agreeing on one alignment needed to connect a pair
  double consistency_m = 1.0;      ///< two loops agree when their alignments differ by less than this ...
  double consistency_deg = 2.0;    ///< ... and this
  /// The best alignment needs this many times the support of any other. Measured: a lidar-only session
  /// starting 12 s into a campus route had 65 loops on the true alignment and 35 on a 180-degree alias.
  double ambiguity_ratio = 1.5;
  /// Candidates (Scan Context similarity >= tau_init) registered per query keyframe, best first.
  int max_verifications_per_query = 2;
  /// A candidate is registered only when its similarity is within this of its query's best one: on an
  /// aliased site the runner-up of a clear best is most often a look-alike place.
  double descriptor_margin = 0.05;
  /// Registrations per session pair, taken rank by rank over the queries (header comment). 0: no cap.
  int max_verifications_per_pair = 60;

  ValidationErrors Validate() const;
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
  int session_a = -1, session_b = -1;
  int queries = 0;           ///< keyframes of b queried
  int candidates = 0;        ///< candidates with similarity >= tau_init
  int skipped_margin = 0;    ///< below their query's best similarity - descriptor_margin
  int skipped_query_cap = 0; ///< beyond max_verifications_per_query
  int skipped_pair_cap = 0;  ///< beyond max_verifications_per_pair
  int verifications = 0, verified = 0, accepted = 0;
};

/// A candidate match chosen for verification: keyframe b of the query session, keyframe a of the database.
struct PairCandidate {
  int keyframe_a = -1, keyframe_b = -1;
  int rank = 0;  ///< 0: its query's best candidate, 1: the second, ...
  double similarity = 0.0, yaw_rad = 0.0;
};

/// The candidates of session b against session a that are worth a registration (MergeParams; header
/// comment), in the order taken: by rank, then most similar first, then by keyframe b and a
/// (deterministic).
std::vector<PairCandidate> ChoosePairCandidates(const SessionIndex& a, const SessionIndex& b,
                                                const LoopCloserParams& loop, const MergeParams& params,
                                                PairMatchStats& stats);

/// Verifies the chosen candidates of session b against session a (indices ia, ib into the session list).
/// Only verified loops are returned; stats counts what was tried.
std::vector<InterSessionLoop> FindInterSessionLoops(SessionIndex& a, int ia, SessionIndex& b, int ib,
                                                    const LoopCloserParams& loop, const MergeParams& params,
                                                    PairMatchStats& stats);

/// Marks the loops of one pair accepted or not (MergeParams, header comment); returns how many were.
int SelectConsistentLoops(std::vector<InterSessionLoop>& loops, const MergeParams& params);

}  // namespace pgff::merge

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
//
// Refinement (refine_voxel_m > 0): a verified loop registers one keyframe scan against an 11-keyframe
// submap, and on the campus its rotation was 0.12-0.16 deg off (median, against ground truth; 0.05-0.08
// deg with ideal sensors), nearly all roll and pitch. Each accepted loop is therefore registered again,
// point-to-plane ICP from the verified transform, between two submaps of the stored keyframe scans
// (SessionIndex::RefinementCloud): the query keyframe's neighbours placed by the query session's own poses
// against the match keyframe's neighbours. The query side's many scans average out the per-scan errors
// that tilt a single scan's fit (the loops' median error fell to 0.11-0.12 deg; RESULTS.md). What stays
// is mostly the sessions' own per-keyframe attitude error: a submap placed by a keyframe's pose is tilted
// with it.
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
  /// Voxel size of the loop refinement's submaps (header comment); 0: no refinement (each loop is its
  /// verification's transform). Measured on the three campus sessions of test_merge_e2e: 0.2, 0.3 and 0.4 m
  /// (the stored scans' resolution and between) gave loops no better than the verification's 0.5 m, at up
  /// to 2.5 times the merge's time.
  double refine_voxel_m = 0.5;
  /// Keyframes either side of each end of a loop in its refinement submap. Same sessions: 2 was worse
  /// than 5 (pair 0-2 loops 0.122 against 0.111 deg median, at 0.2 m), 5, 8 and 11 alike.
  int refine_submap_radius_keyframes = 8;
  double refine_correspondence_m = 0.5;  ///< ICP correspondence distance of the refinement
  double refine_normal_radius_m = 1.0;   ///< normals of the refinement clouds (k <= 20)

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
  int refined = 0;  ///< accepted loops whose refinement passed (the others keep their verified transform)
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

/// The refinement's registration parameters (RefinePrepared): the verification's, with point-to-plane ICP
/// and the refine_* fields of params.
LoopVerificationParams RefinementRegistration(const LoopVerificationParams& verification,
                                              const MergeParams& params);

/// Replaces T_a_b (and T_worldA_worldB) of each accepted loop of sessions a and b by the registration of
/// b's refinement cloud at keyframe_b to a's at keyframe_a (header comment), when that passes the
/// verification's fitness and RMSE thresholds; the loop's information stays the verification's. Returns
/// how many were refined; does nothing when params.refine_voxel_m is 0.
int RefineAcceptedLoops(SessionIndex& a, SessionIndex& b, std::vector<InterSessionLoop>& loops,
                        const LoopVerificationParams& verification, const MergeParams& params);

}  // namespace pgff::merge

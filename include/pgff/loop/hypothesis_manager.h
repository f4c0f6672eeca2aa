// Multi-hypothesis loop closure manager (paper section 3.4, eqs 20-24).
//
// Hypotheses h_1..h_n and the null h_0 ("no valid loop closure") share one normalised distribution:
// P(h_0) + sum_j P(h_j) = 1. A new hypothesis takes its prior mass from all the others in proportion
// (HypothesisPrior). Each Update is one Bayes step (eq 22) with per-hypothesis log-likelihoods and the
// null's; then, in this order: rejection below tau_reject (eq 24), commitment when the posterior ratio
// against every other hypothesis including h_0 exceeds tau_commit (eq 23), expiry after T_max frames
// (section 3.4.4). A hypothesis leaving the set (for any reason) returns its mass to h_0: after a commit the
// loop event is explained, and the remaining alternatives must not be inflated into a second commit by the
// winner's removal. At most H_max are active; adding one more prunes the lowest (possibly the new one).
// Mode "immediate" commits at creation (the paper's baseline); mode "off" rejects at creation.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pgff/loop/params.h"

namespace pgff {

enum class HypothesisStatus { kPending, kCommitted, kRejected, kPruned, kExpired };

/// "pending", "committed", "rejected", "pruned", "expired".
const char* ToString(HypothesisStatus status);

struct PosteriorSample {
  int frame = 0;
  double posterior = 0.0;  ///< P(h_j | z_1:frame) after that frame's update (or the prior at creation)
  double log_likelihood_ratio = 0.0;  ///< log P(z_frame | h_j) - log P(z_frame | h_0) applied (0 at creation)
};

/// h_j of eq 20: (T_rel, P(h_j), t_create, evidence history).
struct Hypothesis {
  int id = -1;
  int query_keyframe = -1;
  int match_keyframe = -1;
  Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();  ///< T_rel
  double log_posterior = 0.0;  ///< log P(h_j | z_1:t); last value once resolved
  int created_frame = 0;       ///< t_create (frame index)
  int resolved_frame = -1;     ///< frame of the decision, -1 while pending
  HypothesisStatus status = HypothesisStatus::kPending;
  std::string reason;
  std::vector<PosteriorSample> history;
};

/// Prior of a new hypothesis: clamp(prior_scale * similarity * fitness, prior_min, 0.9) (params.h).
double HypothesisPrior(double descriptor_similarity, double verification_fitness,
                       const HypothesisParams& params);

/// The odometry prior's factor on it (params.h, prior_odometry_drift_fraction): exp(-d^2 / 2 sigma^2) for a
/// hypothesis that moves the query keyframe correction_m from its odometry pose relative to the match,
/// path_m of odometry apart. 1 when the prior is off (fraction 0) or the mode is not deferred.
double OdometryPriorFactor(double correction_m, double path_m, const HypothesisParams& params);

class HypothesisManager {
 public:
  explicit HypothesisManager(HypothesisParams params);

  /// Adds h_id (ids unique, chosen by the caller) with prior probability prior in (0, 1). In deferred mode
  /// a prior below tau_reject is rejected at once (eq 24 at creation: it never takes mass).
  const Hypothesis& Add(int id, int frame_index, int query_keyframe, int match_keyframe,
                        const Eigen::Isometry3d& T_match_query, double prior);

  struct Decisions {
    std::vector<int> committed, rejected, expired;
  };
  /// One frame of eq 22. Active hypotheses missing from log_likelihoods get null_log_likelihood (no
  /// evidence). Only hypotheses created before frame_index are updated; younger ones only age.
  Decisions Update(int frame_index, const std::map<int, double>& log_likelihoods, double null_log_likelihood);

  const Hypothesis& Get(int id) const;
  const std::map<int, Hypothesis>& All() const { return hypotheses_; }
  const std::vector<int>& ActiveIds() const { return active_; }
  double Posterior(int id) const;
  double NullPosterior() const;
  const HypothesisParams& Params() const { return params_; }

 private:
  void Renormalise();
  void Resolve(int id, HypothesisStatus status, int frame_index, std::string reason);
  void PruneToCapacity(int frame_index);
  void RejectUnlikely(int frame_index, Decisions& decisions);
  void CommitDominant(int frame_index, Decisions& decisions);
  void ExpireOld(int frame_index, Decisions& decisions);

  HypothesisParams params_;
  std::map<int, Hypothesis> hypotheses_;
  std::vector<int> active_;          ///< ids of pending hypotheses, in creation order
  double null_log_posterior_ = 0.0;  ///< log P(h_0 | z_1:t)
};

}  // namespace pgff

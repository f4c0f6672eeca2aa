#include "pgff/loop/hypothesis_manager.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"

namespace pgff {

const char* ToString(HypothesisStatus status) {
  switch (status) {
    case HypothesisStatus::kPending:
      return "pending";
    case HypothesisStatus::kCommitted:
      return "committed";
    case HypothesisStatus::kRejected:
      return "rejected";
    case HypothesisStatus::kPruned:
      return "pruned";
    case HypothesisStatus::kExpired:
      return "expired";
  }
  return "unknown";
}

double HypothesisPrior(double descriptor_similarity, double verification_fitness,
                       const HypothesisParams& params) {
  return std::clamp(params.prior_scale * descriptor_similarity * verification_fitness, params.prior_min, 0.9);
}

double OdometryPriorFactor(double correction_m, double path_m, const HypothesisParams& params) {
  if (params.mode != LoopMode::kDeferred || params.prior_odometry_drift_fraction <= 0.0) return 1.0;
  const double sigma_m = std::max(params.prior_odometry_min_m, params.prior_odometry_drift_fraction * path_m);
  const double z = correction_m / sigma_m;
  return std::max(std::exp(-0.5 * z * z), std::numeric_limits<double>::min());  // stays a valid prior
}

HypothesisManager::HypothesisManager(HypothesisParams params) : params_(std::move(params)) {
  const ValidationErrors errors = params_.Validate();
  PGFF_CHECK(errors.empty(), "invalid HypothesisParams: {}", errors.front());
}

const Hypothesis& HypothesisManager::Get(int id) const {
  const auto it = hypotheses_.find(id);
  PGFF_CHECK(it != hypotheses_.end(), "no hypothesis {}", id);
  return it->second;
}

double HypothesisManager::Posterior(int id) const {
  return std::exp(Get(id).log_posterior);
}

double HypothesisManager::NullPosterior() const {
  return std::exp(null_log_posterior_);
}

void HypothesisManager::Renormalise() {
  // log-sum-exp over {h_0, active h_j}: the denominator of eq 22.
  double max_log = null_log_posterior_;
  for (int id : active_) max_log = std::max(max_log, hypotheses_[id].log_posterior);
  double sum = std::exp(null_log_posterior_ - max_log);
  for (int id : active_) sum += std::exp(hypotheses_[id].log_posterior - max_log);
  const double log_norm = max_log + std::log(sum);
  null_log_posterior_ -= log_norm;
  for (int id : active_) hypotheses_[id].log_posterior -= log_norm;
}

void HypothesisManager::Resolve(int id, HypothesisStatus status, int frame_index, std::string reason) {
  Hypothesis& h = hypotheses_[id];
  h.status = status;
  h.resolved_frame = frame_index;
  h.reason = std::move(reason);
  const auto it = std::find(active_.begin(), active_.end(), id);
  if (it == active_.end()) return;  // resolved at creation (immediate / off): it never held mass
  active_.erase(it);
  // The leaving hypothesis' mass returns to h_0 (log-add), so the others are not inflated by its removal.
  const double hi = std::max(null_log_posterior_, h.log_posterior);
  const double lo = std::min(null_log_posterior_, h.log_posterior);
  null_log_posterior_ = hi + std::log1p(std::exp(lo - hi));
}

const Hypothesis& HypothesisManager::Add(int id, int frame_index, int query_keyframe, int match_keyframe,
                                         const Eigen::Isometry3d& T_match_query, double prior) {
  PGFF_CHECK(!hypotheses_.contains(id), "hypothesis id {} used twice", id);
  PGFF_CHECK(prior > 0.0 && prior < 1.0, "prior must be in (0, 1), got {}", prior);
  Hypothesis& h = hypotheses_[id];
  h.id = id;
  h.query_keyframe = query_keyframe;
  h.match_keyframe = match_keyframe;
  h.T_match_query = T_match_query;
  h.created_frame = frame_index;
  h.log_posterior = std::log(prior);
  h.history.push_back({frame_index, prior, 0.0});
  if (params_.mode == LoopMode::kImmediate) {
    Resolve(id, HypothesisStatus::kCommitted, frame_index, "immediate mode: committed once verified");
  } else if (params_.mode == LoopMode::kOff) {
    Resolve(id, HypothesisStatus::kRejected, frame_index, "loop closure off");
  } else if (prior < params_.tau_reject) {
    Resolve(id, HypothesisStatus::kRejected, frame_index,
            fmt::format("prior {:.3g} < tau_reject {} at creation", prior, params_.tau_reject));
  } else {
    // The new mass comes from h_0 and the active hypotheses in proportion: P_k <- (1 - prior) P_k.
    const double log_rest = std::log1p(-prior);
    null_log_posterior_ += log_rest;
    for (int other : active_) hypotheses_[other].log_posterior += log_rest;
    active_.push_back(id);
    PruneToCapacity(frame_index);
  }
  return h;
}

void HypothesisManager::PruneToCapacity(int frame_index) {
  while (static_cast<int>(active_.size()) > params_.h_max) {
    const auto lowest = std::min_element(active_.begin(), active_.end(), [&](int a, int b) {
      return hypotheses_[a].log_posterior < hypotheses_[b].log_posterior;
    });
    const int id = *lowest;
    Resolve(id, HypothesisStatus::kPruned, frame_index,
            fmt::format("H_max {} reached: lowest posterior {:.4f}", params_.h_max,
                        std::exp(hypotheses_[id].log_posterior)));
  }
}

HypothesisManager::Decisions HypothesisManager::Update(int frame_index,
                                                       const std::map<int, double>& log_likelihoods,
                                                       double null_log_likelihood) {
  Decisions decisions;
  std::map<int, double> applied;  // per updated hypothesis, its log-likelihood this frame
  for (int id : active_) {
    Hypothesis& h = hypotheses_[id];
    if (h.created_frame >= frame_index) continue;
    const auto it = log_likelihoods.find(id);
    applied[id] = it != log_likelihoods.end() ? it->second : null_log_likelihood;
    h.log_posterior += applied[id];
  }
  if (!applied.empty()) {
    null_log_posterior_ += null_log_likelihood;  // eq 22 numerator of h_0 (uniform likelihood)
    Renormalise();
    for (const auto& [id, log_likelihood] : applied) {
      Hypothesis& h = hypotheses_[id];
      h.history.push_back({frame_index, std::exp(h.log_posterior), log_likelihood - null_log_likelihood});
    }
  }
  RejectUnlikely(frame_index, decisions);
  CommitDominant(frame_index, decisions);
  ExpireOld(frame_index, decisions);
  return decisions;
}

void HypothesisManager::RejectUnlikely(int frame_index, Decisions& decisions) {
  const std::vector<int> ids = active_;
  for (int id : ids) {
    const double p = std::exp(hypotheses_[id].log_posterior);
    if (p >= params_.tau_reject) continue;
    Resolve(id, HypothesisStatus::kRejected, frame_index,
            fmt::format("posterior {:.4f} < tau_reject {}", p, params_.tau_reject));
    decisions.rejected.push_back(id);
  }
}

void HypothesisManager::CommitDominant(int frame_index, Decisions& decisions) {
  // Eq 23 can hold for at most one hypothesis (tau_commit > 1): the most probable one.
  if (!active_.empty()) {
    const auto best = std::max_element(active_.begin(), active_.end(), [&](int a, int b) {
      return hypotheses_[a].log_posterior < hypotheses_[b].log_posterior;
    });
    const int id = *best;
    double max_other_log = null_log_posterior_;
    std::string rival = "h_0";
    for (int other : active_) {
      if (other == id || hypotheses_[other].log_posterior <= max_other_log) continue;
      max_other_log = hypotheses_[other].log_posterior;
      rival = fmt::format("h_{}", other);
    }
    const double ratio = std::exp(hypotheses_[id].log_posterior - max_other_log);
    if (ratio <= params_.tau_commit) return;
    Resolve(id, HypothesisStatus::kCommitted, frame_index,
            fmt::format("posterior ratio {:.1f} > tau_commit {} (vs {})", ratio, params_.tau_commit, rival));
    decisions.committed.push_back(id);
  }
}

void HypothesisManager::ExpireOld(int frame_index, Decisions& decisions) {
  const std::vector<int> ids = active_;
  for (int id : ids) {
    const int age = frame_index - hypotheses_[id].created_frame;
    if (age <= params_.t_max_frames) continue;
    Resolve(id, HypothesisStatus::kExpired, frame_index,
            fmt::format("age {} frames > T_max {} (posterior {:.3f})", age, params_.t_max_frames,
                        std::exp(hypotheses_[id].log_posterior)));
    decisions.expired.push_back(id);
  }
}

}  // namespace pgff

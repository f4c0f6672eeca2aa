// SelectConsistentLoops (cross_session.h): the evidence that replaces the odometry gate across sessions.
#include <fmt/format.h>

#include <numbers>

#include "pgff/merge/cross_session.h"

namespace pgff::merge {

namespace {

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

#include "pgff/sim/revisits.h"

#include <cmath>
#include <limits>

#include "pgff/common/error.h"

namespace pgff::sim {

std::vector<LoopTruth> FindTrueRevisits(const std::vector<Eigen::Isometry3d>& T_world_body,
                                        const std::vector<double>& times_s, double radius_m,
                                        double min_gap_s) {
  PGFF_CHECK(T_world_body.size() == times_s.size(), "{} poses for {} times", T_world_body.size(),
             times_s.size());
  std::vector<LoopTruth> loops;
  std::size_t oldest_allowed = 0;  // frames [0, oldest_allowed) are at least min_gap_s older than j
  for (std::size_t j = 0; j < T_world_body.size(); ++j) {
    while (oldest_allowed < j && times_s[j] - times_s[oldest_allowed] >= min_gap_s) ++oldest_allowed;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_i = 0;
    for (std::size_t i = 0; i < oldest_allowed; ++i) {
      const double d = (T_world_body[j].translation() - T_world_body[i].translation()).norm();
      if (d < best) {
        best = d;
        best_i = i;
      }
    }
    if (best > radius_m) continue;
    const Eigen::Vector3d xj = T_world_body[j].linear().col(0), xi = T_world_body[best_i].linear().col(0);
    const double yaw_diff = std::atan2(xi.x() * xj.y() - xi.y() * xj.x(), xi.x() * xj.x() + xi.y() * xj.y());
    loops.push_back({j, best_i, best, std::abs(yaw_diff) * 180.0 / M_PI, times_s[j] - times_s[best_i]});
  }
  return loops;
}

}  // namespace pgff::sim

// Ground-truth loop closures: frame `query` revisits the place of the earlier frame `match`. In common
// because the simulator produces them and eval scores against them, and neither may depend on the other.
#pragma once

#include <cstddef>

namespace pgff {

struct LoopTruth {
  std::size_t query = 0;
  std::size_t match = 0;
  double distance_m = 0.0;    ///< distance between the two frames' true positions
  double yaw_diff_deg = 0.0;  ///< heading difference (any heading counts as a revisit)
  double time_gap_s = 0.0;    ///< time between the two frames
};

}  // namespace pgff

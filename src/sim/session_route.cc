#include "pgff/sim/session_route.h"

#include <fmt/format.h>

#include <algorithm>

#include "pgff/common/error.h"

namespace pgff::sim {

void SessionRoute(World& world, double start_m, bool reverse) {
  if (start_m == 0.0 && !reverse) return;
  std::vector<double> along_m(world.route.size(), 0.0);
  for (std::size_t k = 1; k < world.route.size(); ++k)
    along_m[k] = along_m[k - 1] + (world.route[k].position_world - world.route[k - 1].position_world).norm();
  const double length_m = along_m.empty() ? 0.0 : along_m.back();
  if (!(start_m >= 0.0 && start_m < length_m - 1.0)) {
    throw InputError(fmt::format("route start {} m is not within the {:.0f} m route of world '{}'", start_m,
                                 length_m, world.name));
  }
  if (reverse) {
    std::reverse(world.route.begin(), world.route.end());
    for (double& d : along_m) d = length_m - d;
    std::reverse(along_m.begin(), along_m.end());
    for (RouteSegment& s : world.segments) s = {s.label, length_m - s.end_m, length_m - s.start_m};
    std::reverse(world.segments.begin(), world.segments.end());
  }
  const std::size_t first = static_cast<std::size_t>(
      std::lower_bound(along_m.begin(), along_m.end(), start_m) - along_m.begin());
  world.route.erase(world.route.begin(), world.route.begin() + static_cast<std::ptrdiff_t>(first));
  const double shift_m = along_m[first];
  std::vector<RouteSegment> kept;
  for (const RouteSegment& s : world.segments) {
    if (s.end_m > shift_m) kept.push_back({s.label, std::max(0.0, s.start_m - shift_m), s.end_m - shift_m});
  }
  world.segments = std::move(kept);
}

}  // namespace pgff::sim

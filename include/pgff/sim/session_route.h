// Sessions of one simulated world with their own routes and start points (`pgff merge`, issue 24):
// SimulationParams::route_start_m and route_reverse.
#pragma once

#include "pgff/sim/world.h"

namespace pgff::sim {

/// The world's route walked backwards when reverse, then started start_m along it (the waypoints before
/// dropped; the route's first waypoint is a rest, SplineTrajectory::FromRoute); the segments re-measured
/// along the new route. The mesh is unchanged. Throws InputError when start_m is not within the route.
void SessionRoute(World& world, double start_m, bool reverse);

}  // namespace pgff::sim

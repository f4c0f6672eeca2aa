// SessionRoute (issue 24): sessions of one simulated world with their own routes and start points.
#include "pgff/sim/session_route.h"

#include <gtest/gtest.h>

#include "pgff/common/error.h"

namespace pgff::sim {
namespace {

// A straight 100 m route along x, a waypoint every 10 m, with a segment over 20-50 m.
World StraightWorld() {
  World w;
  w.name = "test";
  for (int k = 0; k <= 10; ++k) w.route.push_back({Eigen::Vector3d(10.0 * k, 0.0, 0.0), 1.4, 0.0});
  w.segments = {{"open", 0.0, 100.0}, {"corridor", 20.0, 50.0}};
  return w;
}

TEST(SessionRoute, StartsTheRouteThatFarAlongAndRemeasuresItsSegments) {
  World w = StraightWorld();
  SessionRoute(w, 25.0, false);
  ASSERT_EQ(w.route.size(), 8u);  // from the first waypoint at or after 25 m: 30 m
  EXPECT_DOUBLE_EQ(w.route.front().position_world.x(), 30.0);
  ASSERT_EQ(w.segments.size(), 2u);
  EXPECT_DOUBLE_EQ(w.segments[0].end_m, 70.0);
  EXPECT_DOUBLE_EQ(w.segments[1].start_m, 0.0);  // the corridor had begun: it starts the route
  EXPECT_DOUBLE_EQ(w.segments[1].end_m, 20.0);
}

TEST(SessionRoute, ReversedTheRouteWalksBackFromItsEnd) {
  World w = StraightWorld();
  SessionRoute(w, 40.0, true);
  ASSERT_EQ(w.route.size(), 7u);
  EXPECT_DOUBLE_EQ(w.route.front().position_world.x(), 60.0);
  EXPECT_DOUBLE_EQ(w.route.back().position_world.x(), 0.0);
  ASSERT_EQ(w.segments.size(), 2u);
  EXPECT_EQ(w.segments[0].label, "corridor");  // 50-80 m of the reversed route, 10-40 m of this one
  EXPECT_DOUBLE_EQ(w.segments[0].start_m, 10.0);
  EXPECT_DOUBLE_EQ(w.segments[0].end_m, 40.0);
}

TEST(SessionRoute, AStartBeyondTheRouteIsAnInputError) {
  World w = StraightWorld();
  EXPECT_THROW(SessionRoute(w, 100.0, false), InputError);
  EXPECT_THROW(SessionRoute(w, -1.0, true), InputError);
  World untouched = StraightWorld();
  SessionRoute(untouched, 0.0, false);
  EXPECT_EQ(untouched.route.size(), 11u);
}

}  // namespace
}  // namespace pgff::sim

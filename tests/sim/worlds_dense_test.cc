// Issue 20, harder worlds and timing: clutter_level 2 lines the road with foliage (more leaf area near it
// than level 1, level 1 untouched), leaf_scale keeps a crown's optical depth with smaller leaves, and the
// varying LiDAR timing (clock drift, per-sweep stamp jitter) moves sweeps as stated and only when on.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pgff/sim/mesh_builder.h"
#include "pgff/sim/platform_errors.h"
#include "pgff/sim/sequence.h"
#include "pgff/sim/worlds.h"
#include "mesh_bytes.h"
#include "worlds_clutter_internal.h"

namespace pgff::sim {
namespace {

std::uint64_t PlyHash(const TriangleMesh& mesh) { return test::Fnv1a(test::MeshPlyBytes(mesh)); }

double LeafArea(const TriangleMesh& mesh, std::size_t t) {
  const Eigen::Vector3i& tri = mesh.triangles[t];
  const Eigen::Vector3f a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
  return 0.5 * static_cast<double>((b - a).cross(c - a).norm());
}

// Leaf area (m^2) of foliage triangles whose first vertex lies within max_lateral_m of a route waypoint.
double FoliageAreaNearRoute(const World& world, double max_lateral_m) {
  double area = 0.0;
  for (std::size_t t = 0; t < world.mesh.triangles.size(); ++t) {
    if (world.mesh.triangle_material[t] != kMatFoliage) continue;
    const Eigen::Vector2d v = world.mesh.vertices[world.mesh.triangles[t][0]].head<2>().cast<double>();
    for (const RouteWaypoint& p : world.route) {
      if ((p.position_world.head<2>() - v).norm() < max_lateral_m) {
        area += LeafArea(world.mesh, t);
        break;
      }
    }
  }
  return area;
}

WorldParams VehicleStreet(int clutter_level) {
  WorldParams p;
  p.vehicle_mode = true;
  p.route_length_m = 150.0;
  p.clutter_level = clutter_level;
  p.crowd_dynamic_fraction = 0.0;
  return p;
}

// Level 1's foliage within 10 m is mostly the street trees of the ideal world (the verge starts at 9.7 m);
// level 2 adds hedges, bushes and trees from 6.7 m on: 1.57x on this street (seed 3).
TEST(DenseWorldTest, LevelTwoPutsMoreLeafAreaWithinTenMetresOfTheRoadThanLevelOne) {
  Rng rng1(3), rng2(3);
  const World level1 = BuildWorld("open", VehicleStreet(1), rng1);
  const World level2 = BuildWorld("open", VehicleStreet(2), rng2);
  const double area1 = FoliageAreaNearRoute(level1, 10.0), area2 = FoliageAreaNearRoute(level2, 10.0);
  EXPECT_GT(area1, 0.0);
  EXPECT_GT(area2, 1.4 * area1) << "level 1 " << area1 << " m^2, level 2 " << area2 << " m^2";
}

// world.ply of `pgff simulate --world open --vehicle --seed 1 --clutter 1 --duration 0.3` at 4d4c66e, the
// commit before level 2 (checked byte for byte against that build's output).
TEST(DenseWorldTest, LevelOneIsTheWorldOfBeforeLevelTwo) {
  SimulationParams p;
  p.world = "open";
  p.seed = 1;
  p.duration_s = 0.3;
  p.world_params.vehicle_mode = true;
  p.world_params.clutter_level = 1;
  const SequenceSimulator simulator(p);
  EXPECT_EQ(PlyHash(simulator.world().mesh), 0xea2d1cdedcdfd290ULL);
}

TEST(DenseWorldTest, LeafScaleKeepsTheLeafAreaWithSmallerLeaves) {
  TriangleMesh big, small;
  Rng rng_big(9), rng_small(9);
  const Eigen::Vector3d center(0, 0, 3), radii(2.0, 2.0, 1.5);
  internal::AddLeafVolume(big, center, radii, 9.0, 0.2, rng_big, 1.0);
  internal::AddLeafVolume(small, center, radii, 9.0, 0.2, rng_small, 0.5);
  EXPECT_NEAR(static_cast<double>(small.NumTriangles()) / big.NumTriangles(), 4.0, 0.01);
  double area_big = 0.0, area_small = 0.0;
  for (std::size_t t = 0; t < big.triangles.size(); ++t) area_big += LeafArea(big, t);
  for (std::size_t t = 0; t < small.triangles.size(); ++t) area_small += LeafArea(small, t);
  // Same expected area (4x the leaves, a quarter of the area each); the sampled sizes differ by a few %.
  EXPECT_NEAR(area_small / area_big, 1.0, 0.05);
  EXPECT_NEAR(area_small / small.NumTriangles() / (area_big / big.NumTriangles()), 0.25, 0.02);
}

TEST(DenseWorldTest, ValidateNamesALeafScaleThatWouldExplodeTheMesh) {
  WorldParams p;
  p.leaf_scale = 0.05;
  const ValidationErrors errors = p.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("leaf_scale"), std::string::npos) << errors[0];
}

TEST(SweepTimingTest, ClockDriftGrowsTheOffsetLinearlyAndJitterHasItsStatedSpread) {
  PlatformErrorTruth truth;
  truth.lidar_time_offset_s = 0.002;
  truth.clock_drift = 30e-6;
  Rng rng(4);
  EXPECT_DOUBLE_EQ(SweepTimeOffset(truth, 100.0, rng), 0.002 + 0.003);
  truth.sweep_stamp_jitter_std_s = 0.001;
  double sum = 0.0, sum2 = 0.0;
  constexpr int kDraws = 20000;
  for (int k = 0; k < kDraws; ++k) {
    const double jitter = SweepTimeOffset(truth, 0.0, rng) - 0.002;
    sum += jitter;
    sum2 += jitter * jitter;
  }
  const double mean = sum / kDraws, stddev = std::sqrt(sum2 / kDraws - mean * mean);
  EXPECT_NEAR(mean, 0.0, 3.0 * 0.001 / std::sqrt(kDraws));
  EXPECT_NEAR(stddev, 0.001, 0.03 * 0.001);
}

TEST(SweepTimingTest, OffByDefaultTheSweepsAndTheDrawnErrorsAreUnchanged) {
  PlatformErrorParams off;
  Rng a(11), b(11);
  const PlatformErrorTruth before = DrawPlatformErrors(off, a);
  PlatformErrorParams on = off;
  on.clock_drift_ppm = 30.0;
  on.sweep_stamp_jitter_std_s = 0.001;
  const PlatformErrorTruth after = DrawPlatformErrors(on, b);
  EXPECT_EQ(before.lidar_time_offset_s, after.lidar_time_offset_s) << "constant offset drawn first";
  EXPECT_TRUE(before.T_nominal_true.isApprox(after.T_nominal_true, 0.0));
  EXPECT_EQ(before.clock_drift, 0.0);
  EXPECT_NEAR(std::abs(after.clock_drift), 30e-6, 1e-18);
  Rng untouched(12), reference(12);
  EXPECT_EQ(SweepTimeOffset(before, 50.0, untouched), before.lidar_time_offset_s);
  EXPECT_EQ(untouched.NextU64(), reference.NextU64()) << "no draw when the jitter is off";
}

TEST(SweepTimingTest, JitterMovesTheSimulatedPointsOfAMovingSensor) {
  SimulationParams p;
  p.world = "corridor";
  p.seed = 2;
  p.duration_s = 6.0;
  SequenceSimulator steady(p);
  p.platform_errors.sweep_stamp_jitter_std_s = 0.005;
  SequenceSimulator jittered(p);
  // Walking at 1.4 m/s past the 2 s rest: a 5 ms jitter moves the sensor by ~7 mm, which changes the range
  // of the beams that face the motion (walls ahead; not the ground or the side walls), so the largest mean
  // point displacement over 8 sweeps is about a millimetre (0.96 mm, seed 2); without jitter it is 0.
  double largest_m = 0.0;
  for (std::size_t frame = 40; frame < 48; ++frame) {
    const Scan a = steady.SimulateFrame(frame), b = jittered.SimulateFrame(frame);
    ASSERT_EQ(a.start_stamp_ns, b.start_stamp_ns) << "the stamps stay nominal";
    ASSERT_GT(a.points_lidar.size(), 1000u);
    double moved_m = 0.0;
    const std::size_t n = std::min(a.points_lidar.size(), b.points_lidar.size());
    for (std::size_t i = 0; i < n; ++i)
      moved_m += (a.points_lidar[i] - b.points_lidar[i]).cast<double>().norm();
    largest_m = std::max(largest_m, moved_m / n);
  }
  EXPECT_GT(largest_m, 3e-4);
}

}  // namespace
}  // namespace pgff::sim

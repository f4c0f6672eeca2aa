// Graph + map together: a committed but wrong loop edge must not corrupt the global map (issue 6), and a
// correct one must make the map consistent where the trajectory revisits.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "../graph/square_loop.h"
#include "pgff/graph/information.h"
#include "pgff/graph/pose_graph.h"
#include "pgff/mapping/global_map.h"

namespace pgff {
namespace {

/// Every keyframe sees the same small patch 2 m ahead (body frame), so map points sit near the path.
KeyframeScan Patch() {
  KeyframeScan s;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      s.x.push_back(2.0f + 0.05f * i), s.y.push_back(0.05f * j), s.z.push_back(0.0f);
    }
  }
  return s;
}

std::vector<Eigen::Isometry3d> Optimise(const test::SquareLoop& s, LoopLoss loss) {
  PoseGraphParams params;
  params.loop_loss = loss;
  PoseGraph graph(params);
  for (std::size_t k = 0; k < s.odometry.size(); ++k) graph.AddNode(static_cast<int>(k), s.odometry[k]);
  for (std::size_t k = 0; k < s.odometry_steps.size(); ++k) {
    graph.AddOdometryEdge(static_cast<int>(k), static_cast<int>(k + 1), s.odometry_steps[k],
                          IsotropicInformation(0.02, 0.003));
  }
  // Wrong: claims keyframe 20 (the far corner) is where keyframe 0 is.
  graph.AddLoopEdge(0, 20, Eigen::Isometry3d::Identity(), IsotropicInformation(0.05, 0.01), 1);
  graph.Optimize();
  return graph.PosesInIdOrder();
}

/// Symmetric Hausdorff distance between the point sets (brute force: the maps are small).
double Hausdorff(const AttributedCloud& a, const AttributedCloud& b) {
  const auto directed = [](const AttributedCloud& from, const AttributedCloud& to) {
    double worst = 0.0;
    for (const Eigen::Vector3f& p : from.points) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3f& q : to.points)
        nearest = std::min(nearest, static_cast<double>((p - q).norm()));
      worst = std::max(worst, nearest);
    }
    return worst;
  };
  return std::max(directed(a, b), directed(b, a));
}

TEST(LoopMap, WrongLoopEdgeUnderCauchyLeavesTheMapIntact) {
  const test::SquareLoop s = test::MakeSquareLoop(10.0, 10, 0.0, 1.0, 0.002, 0.0002, 3);
  const std::vector<KeyframeScan> scans(s.odometry.size(), Patch());
  GlobalMapParams params;
  params.voxel_size_m = 0.01;  // below the patch spacing: the maps compare point by point
  GlobalMap map(params);
  map.Build(scans, s.odometry);
  const AttributedCloud before = map.ToCloud();

  map.Build(scans, Optimise(s, LoopLoss::kCauchy));
  const AttributedCloud robust = map.ToCloud();
  EXPECT_LT(Hausdorff(robust, before), 0.1);

  // Without the robust loss the same edge drags keyframes metres away: the map changes shape.
  map.Build(scans, Optimise(s, LoopLoss::kNone));
  EXPECT_GT(Hausdorff(map.ToCloud(), before), 3.0);
}

}  // namespace
}  // namespace pgff

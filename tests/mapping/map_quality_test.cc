// run.json's map_quality (issue 21): the map residual tells a map at the right poses from one whose
// keyframes disagree, without ground truth.
#include "pgff/mapping/map_quality.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pgff/mapping/global_map.h"

namespace pgff {
namespace {

// The ground and a wall seen from a body at the origin, on a 0.1 m grid.
KeyframeScan GroundAndWall() {
  KeyframeScan scan;
  const auto add = [&](float x, float y, float z) {
    scan.x.push_back(x);
    scan.y.push_back(y);
    scan.z.push_back(z);
  };
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      add(0.1f * i, 0.1f * j - 5.0f, -1.5f);          // ground
      add(10.0f, 0.1f * j - 5.0f, 0.05f * i - 1.5f);  // wall at x = 10
    }
  }
  return scan;
}

double MapResidualOfTwoKeyframes(const Eigen::Isometry3d& T_world_second) {
  GlobalMapParams params;
  params.voxel_size_m = 0.05;
  GlobalMap map(params);
  const KeyframeScan scan = GroundAndWall();
  map.Build({scan, scan}, {Eigen::Isometry3d::Identity(), T_world_second});
  MapResidualParams residual_params;
  residual_params.neighbours = 20;
  return ComputeMapResidual(map.ToCloud(), residual_params).mean_m;
}

TEST(MapQuality, KeyframesThatDisagreeThickenTheMap) {
  const double agreeing = MapResidualOfTwoKeyframes(Eigen::Isometry3d::Identity());
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.translation() = Eigen::Vector3d(0.08, 0.0, 0.08);  // 8 cm into the wall and the ground
  const double disagreeing = MapResidualOfTwoKeyframes(off);
  EXPECT_LT(agreeing, 0.005);
  // Two surfaces 8 cm apart fitted as one: about half the gap.
  EXPECT_GT(disagreeing, 0.025);
  EXPECT_GT(disagreeing, 5.0 * agreeing);
}

// The residual of every point by brute force: its k nearest (itself included), skipped when the k-th is
// farther than the radius. The cell grid must give the same figure, at any map offset (negative cells).
MapResidual BruteForceResidual(const AttributedCloud& cloud, const MapResidualParams& params) {
  std::vector<double> residuals;
  for (const Eigen::Vector3f& q : cloud.points) {
    std::vector<std::pair<double, std::size_t>> d2;
    for (std::size_t i = 0; i < cloud.Size(); ++i)
      d2.emplace_back((cloud.points[i] - q).cast<double>().squaredNorm(), i);
    std::sort(d2.begin(), d2.end());
    if (d2[params.neighbours - 1].first > params.max_radius_m * params.max_radius_m) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t n = 0; n < params.neighbours; ++n) mean += cloud.points[d2[n].second].cast<double>();
    mean /= double(params.neighbours);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t n = 0; n < params.neighbours; ++n) {
      const Eigen::Vector3d d = cloud.points[d2[n].second].cast<double>() - mean;
      cov += d * d.transpose();
    }
    cov /= double(params.neighbours);
    residuals.push_back(
        std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues()(0))));
  }
  MapResidual r;
  r.samples = residuals.size();
  double sum = 0;
  for (double v : residuals) sum += v;
  r.mean_m = sum / residuals.size();
  return r;
}

TEST(MapQuality, CellGridSearchEqualsBruteForceNearestNeighbours) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> across(-3.0f, 3.0f);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  for (const float offset : {0.0f, -1234.5f}) {
    AttributedCloud cloud;
    for (int i = 0; i < 1500; ++i) {  // a noisy slanted plane, plus sparse points that have no surface
      const float x = across(rng), y = across(rng);
      cloud.points.emplace_back(x + offset, y - offset, 0.3f * x + noise(rng) + offset);
      if (i % 10 == 0)
        cloud.points.emplace_back(8.0f * across(rng) + offset, 8.0f * across(rng), 5.0f + offset);
    }
    MapResidualParams params;
    params.max_samples = cloud.Size();  // every point
    params.max_radius_m = 0.5;
    const MapResidual grid = ComputeMapResidual(cloud, params);
    const MapResidual brute = BruteForceResidual(cloud, params);
    EXPECT_EQ(grid.samples, brute.samples) << "offset " << offset;
    EXPECT_NEAR(grid.mean_m, brute.mean_m, 1e-9) << "offset " << offset;
    EXPECT_GT(grid.mean_m, 0.01);           // the 2 cm noise
    EXPECT_LT(grid.samples, cloud.Size());  // the sparse points were left out
  }
}

}  // namespace
}  // namespace pgff

#include "pgff/odometry/preprocess.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pgff {
namespace {

double ElevationDeg(const Eigen::Vector3f& p) {
  return std::atan2(static_cast<double>(p.z()),
                    std::hypot(static_cast<double>(p.x()), static_cast<double>(p.y()))) *
         180.0 / M_PI;
}

TEST(PreprocessTest, ElevationCorrectionTurnsEachPointInItsVerticalPlane) {
  Scan scan;
  scan.points_lidar = {{10.0f, 0.0f, 0.0f}, {-3.0f, 4.0f, -1.0f}, {0.0f, -50.0f, 8.0f}, {0.0f, 0.0f, 2.0f}};
  const Scan before = scan;
  CorrectElevation(scan, 0.205);
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3f& a = before.points_lidar[i];
    const Eigen::Vector3f& b = scan.points_lidar[i];
    EXPECT_NEAR(ElevationDeg(b), ElevationDeg(a) + 0.205, 1e-5) << i;
    EXPECT_NEAR(b.norm(), a.norm(), 1e-5 * a.norm()) << i;                       // range kept
    EXPECT_NEAR(std::atan2(b.y(), b.x()), std::atan2(a.y(), a.x()), 1e-6) << i;  // azimuth kept
  }
  // 50 m away at 9 deg up, 0.205 deg moves the point by 18 cm, mostly upwards.
  EXPECT_NEAR((scan.points_lidar[2] - before.points_lidar[2]).norm(), 50.64 * 0.205 * M_PI / 180.0, 1e-3);
  EXPECT_GT(scan.points_lidar[2].z(), before.points_lidar[2].z());
  EXPECT_EQ(scan.points_lidar[3], before.points_lidar[3]);  // on the z axis: no vertical plane, left

  Scan same = before;
  CorrectElevation(same, 0.0);
  EXPECT_EQ(same.points_lidar, before.points_lidar);
  // The opposite correction undoes it.
  CorrectElevation(scan, -0.205);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_LT((scan.points_lidar[i] - before.points_lidar[i]).norm(), 1e-5) << i;
}

}  // namespace
}  // namespace pgff

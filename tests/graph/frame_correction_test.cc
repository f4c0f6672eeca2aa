#include "pgff/graph/frame_correction.h"

#include <gtest/gtest.h>

#include "pgff/lie/se3.h"

namespace pgff {
namespace {

std::vector<Eigen::Isometry3d> Walk(int n) {
  std::vector<Eigen::Isometry3d> poses;
  for (int f = 0; f < n; ++f) {
    lie::Vector6d xi;
    xi << 0.5 * f, 0.1 * f, 0.0, 0.0, 0.0, 0.05 * f;
    poses.push_back(lie::ExpSE3(xi));
  }
  return poses;
}

TEST(CorrectFramePoses, UnchangedKeyframesLeaveTheOdometry) {
  const auto odom = Walk(10);
  const std::vector<std::size_t> kf = {0, 4, 8};
  const auto corrected = CorrectFramePoses(odom, kf, {odom[0], odom[4], odom[8]});
  for (std::size_t f = 0; f < odom.size(); ++f) EXPECT_TRUE(corrected[f].isApprox(odom[f], 1e-12));
}

TEST(CorrectFramePoses, FramesFollowTheirPrecedingKeyframe) {
  const auto odom = Walk(10);
  const std::vector<std::size_t> kf = {1, 4, 8};
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(0.0, 0.0, 3.0);
  shift.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).matrix();
  const std::vector<Eigen::Isometry3d> kf_corrected = {odom[1], shift * odom[4], odom[8]};
  const auto corrected = CorrectFramePoses(odom, kf, kf_corrected);
  EXPECT_TRUE(corrected[0].isApprox(odom[0], 1e-12));  // before the first keyframe: carried by keyframe 0
  EXPECT_TRUE(corrected[3].isApprox(odom[3], 1e-12));
  for (std::size_t f = 4; f < 8; ++f) EXPECT_TRUE(corrected[f].isApprox(shift * odom[f], 1e-12)) << f;
  EXPECT_TRUE(corrected[9].isApprox(odom[9], 1e-12));
  // The relative motion since the keyframe is kept exactly.
  EXPECT_TRUE((corrected[4].inverse() * corrected[6]).isApprox(odom[4].inverse() * odom[6], 1e-12));
}

}  // namespace
}  // namespace pgff

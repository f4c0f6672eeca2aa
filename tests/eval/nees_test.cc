#include "pgff/eval/nees.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace pgff::eval {
namespace {

Eigen::Isometry3d Pose(double yaw_rad, double roll_rad, const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

// A curved reference path; the estimate is the same path seen in a filter's own gauge (rotated by 0.7 rad
// about z and shifted), plus known errors that grow after the start.
struct Case {
  Trajectory ref, est;
  std::vector<PoseCovariance6> covariances;
};

Case GaugeShiftedPath(double error_position_m, double error_roll_rad, double sigma_position_m,
                      double sigma_rotation_rad) {
  Case c;
  const Eigen::Isometry3d gauge = Pose(0.7, 0.0, Eigen::Vector3d(3.0, -2.0, 0.5));
  for (int k = 0; k < 20; ++k) {
    const Eigen::Isometry3d T_ref =
        Pose(0.1 * k, 0.02 * std::sin(k), Eigen::Vector3d(k, 0.3 * k * k / 20.0, 0.1 * k));
    c.ref.Add(1000 * k, T_ref);
    // est = gauge^-1 * (T_ref with errors): the errors are in the reference frame, the gauge undoes them.
    Eigen::Isometry3d T_err = T_ref;
    if (k > 0) {
      T_err.translation() += Eigen::Vector3d(error_position_m, 0.0, 0.0);
      T_err.linear() =
          T_err.linear() * Eigen::AngleAxisd(error_roll_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
    }
    c.est.Add(1000 * k, gauge.inverse() * T_err);
    PoseCovariance6 P = PoseCovariance6::Zero();
    P.diagonal() << Eigen::Vector3d::Constant(sigma_rotation_rad * sigma_rotation_rad),
        Eigen::Vector3d::Constant(sigma_position_m * sigma_position_m);
    c.covariances.push_back(P);
  }
  return c;
}

TEST(AnchoredPoseNees, GaugeOnlyDifferenceGivesZero) {
  const Case c = GaugeShiftedPath(0.0, 0.0, 0.01, 0.001);
  const NeesResult r = ComputeAnchoredPoseNees(c.ref, c.est, c.covariances);
  EXPECT_EQ(r.n, 20u);
  EXPECT_NEAR(r.mean, 0.0, 1e-12);
  EXPECT_NEAR(r.median, 0.0, 1e-12);
}

TEST(AnchoredPoseNees, KnownErrorsGiveTheirMahalanobisNorm) {
  // 2 cm of position error against sigma 1 cm (4) plus 0.003 rad of roll against 0.001 rad (9): 13 per
  // pose after the first, whose error is 0 by the anchor.
  const Case c = GaugeShiftedPath(0.02, 0.003, 0.01, 0.001);
  const NeesResult r = ComputeAnchoredPoseNees(c.ref, c.est, c.covariances);
  EXPECT_EQ(r.n, 20u);
  EXPECT_NEAR(r.mean, 13.0 * 19.0 / 20.0, 1e-6);
  EXPECT_NEAR(r.median, 13.0, 1e-6);
}

TEST(AnchoredPoseNees, SingularCovariancesAreSkippedAndCounted) {
  Case c = GaugeShiftedPath(0.02, 0.0, 0.01, 0.001);
  c.covariances[3].setZero();
  const NeesResult r = ComputeAnchoredPoseNees(c.ref, c.est, c.covariances);
  EXPECT_EQ(r.n, 19u);
  EXPECT_EQ(r.skipped, 1u);
  const NeesResult empty = ComputeAnchoredPoseNees(Trajectory{}, Trajectory{}, {});
  EXPECT_EQ(empty.n, 0u);
  EXPECT_TRUE(std::isnan(empty.mean));
}

// Increments with a known error (0.03 m along x and 0.02 rad about x at every step after the first): the
// ratios are those sizes per axis over the sigmas, whatever gauge the estimate is in.
TEST(IncrementSigmaRatios, KnownIncrementErrorsGiveTheirRatio) {
  Trajectory ref, est;
  std::vector<PoseCovariance6> covariances;
  const Eigen::Isometry3d gauge = Pose(0.7, 0.1, Eigen::Vector3d(3.0, -2.0, 0.5));
  Eigen::Isometry3d T_est = gauge;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Isometry3d T_ref =
        Pose(0.1 * k, 0.02 * std::sin(k), Eigen::Vector3d(k, 0.3 * k * k / 20.0, 0.1 * k));
    if (k > 0) {
      const Eigen::Isometry3d d_ref = ref.poses.back().inverse(Eigen::Isometry) * T_ref;
      T_est = T_est * d_ref * Pose(0.0, 0.02, Eigen::Vector3d(0.03, 0.0, 0.0));
    }
    ref.Add(1000 * k, T_ref);
    est.Add(1000 * k, T_est);
    PoseCovariance6 P = PoseCovariance6::Zero();
    P.diagonal() << 1e-4, 1e-4, 1e-4, 4e-4, 4e-4, 4e-4;  // sigma_rot 0.01 rad, sigma_pos 0.02 m
    covariances.push_back(P);
  }
  const IncrementSigmaRatios r = ComputeIncrementSigmaRatios(ref, est, covariances);
  EXPECT_EQ(r.n, 11u);
  EXPECT_NEAR(r.position, 0.03 / std::sqrt(3.0) / 0.02, 1e-9);
  EXPECT_NEAR(r.rotation, 0.02 / std::sqrt(3.0) / 0.01, 1e-9);
  // A perfect estimate gives 0; a zero covariance is skipped.
  covariances[5].setZero();
  const IncrementSigmaRatios perfect = ComputeIncrementSigmaRatios(ref, ref, covariances);
  EXPECT_EQ(perfect.n, 10u);
  EXPECT_NEAR(perfect.position, 0.0, 1e-9);
  EXPECT_NEAR(perfect.rotation, 0.0, 1e-9);
}

}  // namespace
}  // namespace pgff::eval

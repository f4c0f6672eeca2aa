// The constant-velocity model of LiDAR-only mode: exact on constant twists, a covariance that matches
// sampled errors, deskew poses on the same twist.
#include "pgff/odometry/motion_model.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "pgff/common/rng.h"
#include "pgff/imu/deskew.h"
#include "pgff/lie/se3.h"

namespace pgff {
namespace {

constexpr TimeNs kFrameNs = 100'000'000;  // 10 Hz

NavState PoseState(const Eigen::Isometry3d& T, TimeNs stamp_ns) {
  NavState x;
  x.stamp_ns = stamp_ns;
  x.R_world_imu = T.linear();
  x.p_world_imu = T.translation();
  return x;
}

lie::Vector6d Twist() {
  lie::Vector6d xi;
  xi << 5.0, 0.3, -0.1, 0.02, -0.01, 0.4;  // [rho m/s; phi rad/s]: a turning car
  return xi;
}

TEST(ConstantVelocityModelTest, PredictsAConstantTwistExactly) {
  ConstantVelocityModel model{MotionModelParams{}};
  Eigen::Isometry3d T0 = lie::ExpSE3((lie::Vector6d() << 1, 2, 3, 0.1, 0.2, 0.3).finished());
  const Eigen::Isometry3d T1 = T0 * lie::ExpSE3(Twist() * 0.1);
  const Eigen::Isometry3d T2_true = T1 * lie::ExpSE3(Twist() * 0.1);
  state::Cov P;
  model.Start(0, P);
  EXPECT_FALSE(model.has_twist());
  model.Correct(PoseState(T0, 0));
  model.Correct(PoseState(T1, kFrameNs));
  ASSERT_TRUE(model.has_twist());
  const MotionPrediction pred = model.Predict(PoseState(T1, kFrameNs), P, kFrameNs, 2 * kFrameNs);
  EXPECT_EQ(pred.state.stamp_ns, 2 * kFrameNs);
  EXPECT_LT((pred.state.p_world_imu - T2_true.translation()).norm(), 1e-9);
  EXPECT_LT((pred.state.R_world_imu - T2_true.linear()).norm(), 1e-9);
  // The deskew poses lie on the same twist: the sweep midpoint is T1 Exp(xi 0.05).
  const Eigen::Isometry3d mid = InterpolatePose(pred.poses, kFrameNs + kFrameNs / 2);
  const Eigen::Isometry3d mid_true = T1 * lie::ExpSE3(Twist() * 0.05);
  EXPECT_LT((mid.translation() - mid_true.translation()).norm(), 1e-4);
  EXPECT_LT((mid.linear() - mid_true.linear()).norm(), 1e-6);
}

TEST(ConstantVelocityModelTest, WithoutATwistItPredictsStandingStillWithTheInitialUncertainty) {
  MotionModelParams params;
  ConstantVelocityModel model{params};
  state::Cov P;
  const NavState x0 = model.Start(0, P);
  const MotionPrediction pred = model.Predict(x0, P, 0, kFrameNs);
  EXPECT_LT(pred.state.p_world_imu.norm(), 1e-12);
  const double expected_pos = params.initial_sigma_position_m * params.initial_sigma_position_m +
                              params.sigma_position_m_per_sqrt_s * params.sigma_position_m_per_sqrt_s * 0.1;
  EXPECT_NEAR(pred.P(state::kPos, state::kPos), expected_pos, 1e-9);
  // The velocity and bias blocks never couple to the pose.
  EXPECT_EQ((pred.P.block<6, 9>(0, state::kVel).norm()), 0.0);
  EXPECT_EQ(pred.P(state::kBa + 2, state::kBa + 2), kInertBlockVariance);
}

// Monte-Carlo check of F: sample posterior errors of T1, predict each, compare the spread with pred.P.
TEST(ConstantVelocityModelTest, PropagatedCovarianceMatchesSampledErrors) {
  MotionModelParams params;
  params.sigma_position_m_per_sqrt_s = 1e-6;  // isolate F P F^T
  params.sigma_rotation_rad_per_sqrt_s = 1e-6;
  ConstantVelocityModel model{params};
  const Eigen::Isometry3d T0 = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d T1 = T0 * lie::ExpSE3(Twist() * 0.1);
  model.Correct(PoseState(T0, 0));
  model.Correct(PoseState(T1, kFrameNs));
  state::Cov P = state::Cov::Identity() * kInertBlockVariance;
  Eigen::Matrix<double, 6, 6> P_pose = Eigen::Matrix<double, 6, 6>::Zero();
  P_pose.diagonal() << 0.02 * 0.02, 0.03 * 0.03, 0.01 * 0.01, 0.05 * 0.05, 0.05 * 0.05, 0.05 * 0.05;
  P.topLeftCorner<6, 6>() = P_pose;
  const NavState x1 = PoseState(T1, kFrameNs);
  const MotionPrediction pred = model.Predict(x1, P, kFrameNs, 2 * kFrameNs);
  Rng rng(7);
  const int n = 20000;
  Eigen::Matrix<double, 6, 6> sampled = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix<double, 6, 6> L = P_pose.llt().matrixL();
  for (int k = 0; k < n; ++k) {
    Eigen::Matrix<double, 6, 1> e;
    for (int j = 0; j < 6; ++j) e[j] = rng.Gaussian();
    state::Vec delta = state::Vec::Zero();
    delta.head<6>() = L * e;
    const NavState x = Boxplus(x1, delta);
    // The same twist from the perturbed posterior (the model holds its twist).
    const Eigen::Isometry3d T2 = x.T_world_imu() * lie::ExpSE3(Twist() * 0.1);
    NavState x2 = PoseState(T2, 2 * kFrameNs);
    const state::Vec err = Boxminus(x2, pred.state);
    sampled += err.head<6>() * err.head<6>().transpose();
  }
  sampled /= n;
  const Eigen::Matrix<double, 6, 6> expected = pred.P.topLeftCorner<6, 6>();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(sampled(i, i), expected(i, i), 0.05 * expected(i, i)) << "diagonal " << i;
  }
  // The lever arm couples rotation into position (off-diagonal non-zero and matched).
  EXPECT_GT(std::abs(expected(state::kPos + 1, state::kRot + 2)), 1e-5);
  EXPECT_NEAR(sampled(state::kPos + 1, state::kRot + 2), expected(state::kPos + 1, state::kRot + 2),
              0.1 * std::abs(expected(state::kPos + 1, state::kRot + 2)));
}

}  // namespace
}  // namespace pgff

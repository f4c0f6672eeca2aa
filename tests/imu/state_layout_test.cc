#include "pgff/imu/state_layout.h"

#include <gtest/gtest.h>

#include "pgff/common/rng.h"
#include "pgff/lie/so3.h"

namespace pgff {
namespace {

NavState RandomState(Rng& rng) {
  NavState x;
  x.stamp_ns = 123;
  x.R_world_imu = lie::ExpSO3(Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian()));
  x.p_world_imu = 10.0 * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  x.v_world_imu = Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  x.gyro_bias = 1e-3 * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  x.accel_bias = 1e-2 * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  return x;
}

TEST(StateLayoutTest, BlocksTileTheErrorState) {
  EXPECT_EQ(state::kRot, 0);
  EXPECT_EQ(state::kPos, state::kRot + 3);
  EXPECT_EQ(state::kVel, state::kPos + 3);
  EXPECT_EQ(state::kBg, state::kVel + 3);
  EXPECT_EQ(state::kBa, state::kBg + 3);
  EXPECT_EQ(state::kDim, state::kBa + 3);
}

TEST(StateLayoutTest, BoxminusInvertsBoxplus) {
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const NavState x = RandomState(rng);
    state::Vec d;
    for (int k = 0; k < state::kDim; ++k) d[k] = 0.5 * rng.Gaussian();
    const NavState y = Boxplus(x, d);
    EXPECT_LT((Boxminus(y, x) - d).norm(), 1e-12);
    EXPECT_EQ(y.stamp_ns, x.stamp_ns);
    EXPECT_LT((Boxplus(x, Boxminus(y, x)).R_world_imu - y.R_world_imu).norm(), 1e-12);
  }
}

TEST(StateLayoutTest, RotationPerturbationIsInTheBodyFrame) {
  NavState x;
  x.R_world_imu = lie::RotationFromRollPitchYaw(0.0, 0.0, M_PI / 2);  // body x = world y
  state::Vec d = state::Vec::Zero();
  d[state::kRot + 0] = 0.1;  // about body x
  const Eigen::Matrix3d R = Boxplus(x, d).R_world_imu;
  EXPECT_LT((R - lie::ExpSO3(Eigen::Vector3d(0.0, 0.1, 0.0)) * x.R_world_imu).norm(), 1e-12);
  d.setZero();
  d[state::kPos + 2] = 2.0;  // position in the world frame
  EXPECT_DOUBLE_EQ(Boxplus(x, d).p_world_imu.z(), 2.0);
}

}  // namespace
}  // namespace pgff

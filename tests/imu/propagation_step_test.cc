#include "pgff/imu/propagation_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pgff/lie/so3.h"

namespace pgff {
namespace {

NavState SomeState() {
  NavState x;
  x.R_world_imu = lie::RotationFromRollPitchYaw(0.3, -0.2, 1.1);
  x.p_world_imu = Eigen::Vector3d(5.0, -2.0, 1.0);
  x.v_world_imu = Eigen::Vector3d(1.2, 0.4, -0.1);
  x.gyro_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  x.accel_bias = Eigen::Vector3d(0.05, 0.1, -0.08);
  return x;
}

ImuInput SomeInput() {
  return {Eigen::Vector3d(0.4, -0.9, 1.5), Eigen::Vector3d(1.0, -0.5, 9.9)};
}

/// Numeric Jacobian of x' = f(x (+) d) (-) f(x) in d, central differences.
state::Cov NumericF(const NavState& x, const ImuInput& u, double dt) {
  state::Cov F;
  const NavState y = PredictMean(x, u, dt);
  const double h = 1e-6;
  for (int k = 0; k < state::kDim; ++k) {
    state::Vec d = state::Vec::Zero();
    d[k] = h;
    F.col(k) =
        (Boxminus(PredictMean(Boxplus(x, d), u, dt), y) - Boxminus(PredictMean(Boxplus(x, -d), u, dt), y)) /
        (2.0 * h);
  }
  return F;
}

/// Numeric G: the input noise enters as w_m - n_g, a_m - n_a; divided by dt (propagation_step.h).
Eigen::Matrix<double, state::kDim, 6> NumericGInput(const NavState& x, const ImuInput& u, double dt) {
  Eigen::Matrix<double, state::kDim, 6> G;
  const NavState y = PredictMean(x, u, dt);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    ImuInput plus = u, minus = u;
    Eigen::Vector3d& p = k < 3 ? plus.gyro_rad_s : plus.accel_mps2;
    Eigen::Vector3d& m = k < 3 ? minus.gyro_rad_s : minus.accel_mps2;
    p[k % 3] -= h;
    m[k % 3] += h;
    G.col(k) =
        (Boxminus(PredictMean(x, plus, dt), y) - Boxminus(PredictMean(x, minus, dt), y)) / (2.0 * h * dt);
  }
  return G;
}

TEST(PropagationStepTest, JacobiansMatchNumericDifferences) {
  for (double dt : {0.005, 0.05, 0.3}) {
    const StepJacobians J = ComputeStepJacobians(SomeState(), SomeInput(), dt);
    const state::Cov F_num = NumericF(SomeState(), SomeInput(), dt);
    const auto G_num = NumericGInput(SomeState(), SomeInput(), dt);
    const double f_err = (J.F - F_num).cwiseAbs().maxCoeff();
    const double g_err = (J.G.leftCols<6>() - G_num).cwiseAbs().maxCoeff();
    std::printf("[ measure ] dt %.3f s: max |F - F_numeric| %.2g, max |G - G_numeric| %.2g\n", dt, f_err,
                g_err);
    EXPECT_LT(f_err, 1e-7) << "dt " << dt << "\nF\n" << J.F << "\nnumeric\n" << F_num;
    EXPECT_LT(g_err, 1e-7) << "dt " << dt;
    const auto G_bias_gyro = J.G.block<3, 3>(state::kBg, noise::kGyroBias);
    const auto G_bias_accel = J.G.block<3, 3>(state::kBa, noise::kAccelBias);
    EXPECT_TRUE(G_bias_gyro.isIdentity());
    EXPECT_TRUE(G_bias_accel.isIdentity());
  }
}

TEST(PropagationStepTest, CovarianceGrowsByTheNoiseDensities) {
  // From P = 0 at rest and level, one step of dt: var(theta) = sg^2 dt, var(v_y) = sa^2 dt + (g dt / 2)^2
  // sg^2 dt (gyro noise tilts the mid-step attitude), var(p_z) = sa^2 dt^3 / 4 (noise held over the step),
  // var(b) = rw^2 dt.
  ImuParams params;
  NavState x;
  state::Cov P = state::Cov::Zero();
  const double dt = 0.01;
  PropagateStep(x, P, {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)}, dt,
                ContinuousNoiseCovariance(params));
  const double sg2 = params.gyro_noise_density * params.gyro_noise_density;
  const double sa2 = params.accel_noise_density * params.accel_noise_density;
  EXPECT_NEAR(P(state::kRot, state::kRot), sg2 * dt, 1e-6 * sg2 * dt);
  const double tilt2 = std::pow(9.81 * dt / 2.0, 2) * sg2 * dt;
  EXPECT_NEAR(P(state::kVel + 1, state::kVel + 1), sa2 * dt + tilt2, 1e-9 * sa2 * dt);
  EXPECT_NEAR(P(state::kVel + 2, state::kVel + 2), sa2 * dt, 1e-9 * sa2 * dt);
  EXPECT_NEAR(P(state::kPos + 2, state::kPos + 2), sa2 * dt * dt * dt / 4.0, 1e-6 * sa2 * dt * dt * dt);
  EXPECT_NEAR(P(state::kBa, state::kBa), params.accel_bias_random_walk * params.accel_bias_random_walk * dt,
              1e-18);
  EXPECT_LT((x.p_world_imu).norm(), 1e-15);  // level at rest: 9.81 up cancels gravity
}

}  // namespace
}  // namespace pgff

#include "pgff/imu/initializer.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "imu_test_util.h"
#include "pgff/common/error.h"

namespace pgff {
namespace {

using test::ConstantTwistTrajectory;

/// The bmi088 preset without the initial accel bias (a bias is indistinguishable from a tilt at rest).
sim::ImuPreset TestPreset() {
  sim::ImuPreset preset = sim::ImuPresetByName("bmi088");
  preset.accel_bias_initial_std = 0.0;
  preset.gyro_bias_initial_std = 0.02;
  return preset;
}

StaticInitResult InitialiseFrom(const sim::ContinuousTrajectory& trajectory, const sim::ImuPreset& preset,
                                const ImuParams& params, sim::SynthesizedImu* imu_out = nullptr) {
  Rng rng(17);
  const sim::SynthesizedImu imu =
      sim::SynthesizeImu(trajectory, preset, 200.0, 0.0, 1.0, test::kEpochNs, rng);
  StaticInitializer init(params);
  for (const ImuSample& s : imu.samples) {
    init.Add(s);
    if (init.WindowComplete()) break;
  }
  EXPECT_TRUE(init.WindowComplete());
  if (imu_out != nullptr) *imu_out = imu;
  return init.Initialize();
}

TEST(StaticInitializerTest, RecoversRollPitchAndGyroBiasOfATiltedStaticImu) {
  ConstantTwistTrajectory::Motion m;
  m.R0 = lie::RotationFromRollPitchYaw(0.25, -0.4, 1.3);
  const ConstantTwistTrajectory trajectory(m, -1.0, 2.0);
  ImuParams params;
  params.init_duration_s = 0.5;
  sim::SynthesizedImu imu;
  const StaticInitResult r = InitialiseFrom(trajectory, TestPreset(), params, &imu);
  ASSERT_TRUE(r.ok) << r.report.failure;
  const Eigen::Vector3d rpy = lie::RollPitchYawFromRotation(r.state.R_world_imu);
  const double n = static_cast<double>(r.report.samples_used);
  // 4 sigma of the mean of n samples: accel noise / g for the tilt, gyro noise for the bias.
  const double white_accel = TestPreset().accel_noise_density * std::sqrt(200.0);
  const double white_gyro = TestPreset().gyro_noise_density * std::sqrt(200.0);
  const double tilt_tol = 4.0 * white_accel / std::sqrt(n) / 9.81, bias_tol = 4.0 * white_gyro / std::sqrt(n);
  const double bias_err = (r.state.gyro_bias - imu.gyro_bias_rad_s.front()).cwiseAbs().maxCoeff();
  std::printf(
      "[ measure ] init: roll err %.2g, pitch err %.2g rad (tol %.2g); gyro bias err %.2g rad/s "
      "(tol %.2g, true |b| %.2g); %zu samples\n",
      rpy.x() - 0.25, rpy.y() + 0.4, tilt_tol, bias_err, bias_tol, imu.gyro_bias_rad_s.front().norm(),
      r.report.samples_used);
  EXPECT_NEAR(rpy.x(), 0.25, tilt_tol);
  EXPECT_NEAR(rpy.y(), -0.4, tilt_tol);
  EXPECT_NEAR(rpy.z(), 0.0, 1e-12);  // yaw is the gauge
  EXPECT_LT(bias_err, bias_tol);
  EXPECT_GT(imu.gyro_bias_rad_s.front().norm(), 5.0 * bias_tol);  // the bias was there to be found
  EXPECT_TRUE(r.state.accel_bias.isZero());
  EXPECT_TRUE(r.state.v_world_imu.isZero());
  EXPECT_EQ(r.state.gravity_world, Eigen::Vector3d(0.0, 0.0, -9.81));
  EXPECT_EQ(r.state.stamp_ns, test::StampAt(0.5));
  EXPECT_EQ(r.report.samples_used, 101u);
  EXPECT_NEAR(r.report.mean_accel_norm_mps2, 9.81, 0.01);
  EXPECT_NEAR(r.report.gyro_noise_density_seen.mean(), TestPreset().gyro_noise_density,
              0.2 * TestPreset().gyro_noise_density);
}

TEST(StaticInitializerTest, InitialCovarianceHasTheDocumentedValues) {
  ConstantTwistTrajectory::Motion m;
  m.R0 = lie::RotationFromRollPitchYaw(0.0, 0.5, 0.0);  // pitched: body z is not world z
  const ConstantTwistTrajectory trajectory(m, -1.0, 2.0);
  ImuParams params;
  const StaticInitResult r = InitialiseFrom(trajectory, sim::NoiseFree(TestPreset()), params);
  ASSERT_TRUE(r.ok);
  using namespace state;
  const double tilt = params.init_accel_bias_std_mps2 / 9.81;
  // World-frame diag(tilt^2, tilt^2, yaw^2) seen in the body: R^T Sigma R.
  const Eigen::Matrix3d R = r.state.R_world_imu;
  const Eigen::Vector3d var_world(tilt * tilt, tilt * tilt,
                                  params.init_yaw_std_rad * params.init_yaw_std_rad);
  EXPECT_LT((r.P.block<3, 3>(kRot, kRot) - R.transpose() * var_world.asDiagonal() * R).norm(), 1e-15);
  EXPECT_NEAR(r.P(kRot + 2, kRot + 2), std::pow(std::sin(0.5) * tilt, 2) + std::pow(std::cos(0.5) * 1e-3, 2),
              1e-12);
  EXPECT_DOUBLE_EQ(r.P(kPos, kPos), 1e-6);
  EXPECT_DOUBLE_EQ(r.P(kVel + 1, kVel + 1), 1e-4);
  EXPECT_NEAR(r.P(kBg, kBg), 2e-5 * 2e-5 * 0.5, 1e-18);  // noise-free: only the drift in the window
  EXPECT_DOUBLE_EQ(r.P(kBa + 2, kBa + 2), 0.05 * 0.05);
  EXPECT_EQ(r.P, r.P.transpose());
}

TEST(StaticInitializerTest, ShakingDuringInitialisationIsReported) {
  const test::ShakingTrajectory trajectory(Eigen::Matrix3d::Identity(), 0.02, 2.0);  // 3.2 m/s^2 peak
  const StaticInitResult r = InitialiseFrom(trajectory, TestPreset(), ImuParams{});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.report.failure.find("moving during initialisation"), std::string::npos) << r.report.failure;
  EXPECT_GT(r.report.accel_std_mps2.x(), 1.0);
}

TEST(StaticInitializerTest, AccelInGIsScaledFromGravityWhenAsked) {
  ConstantTwistTrajectory::Motion m;
  m.R0 = lie::RotationFromRollPitchYaw(-0.3, 0.1, 0.0);
  const ConstantTwistTrajectory trajectory(m, -1.0, 2.0);
  ImuSamples samples = test::NoiseFreeImu(trajectory, 200.0, 0.0, 1.0);
  for (ImuSample& s : samples) s.accel_mps2 /= 9.80665;
  ImuParams params;
  StaticInitializer plain(params);
  params.accel_scale_from_gravity = true;
  StaticInitializer scaled(params);
  for (const ImuSample& s : samples) {
    plain.Add(s);
    scaled.Add(s);
  }
  const StaticInitResult without = plain.Initialize(), with = scaled.Initialize();
  EXPECT_FALSE(without.ok);
  EXPECT_NE(without.report.failure.find("not gravity"), std::string::npos) << without.report.failure;
  ASSERT_TRUE(with.ok) << with.report.failure;
  EXPECT_NEAR(with.report.accel_scale, 9.80665, 1e-9);
  EXPECT_DOUBLE_EQ(WithInitialisedAccelScale(params, with.report).accel_scale, with.report.accel_scale);
  const Eigen::Vector3d rpy = lie::RollPitchYawFromRotation(with.state.R_world_imu);
  EXPECT_NEAR(rpy.x(), -0.3, 1e-12);
  EXPECT_NEAR(rpy.y(), 0.1, 1e-12);
}

TEST(StaticInitializerTest, WindowNeedsTheDurationAndOrderedSamples) {
  ImuParams params;
  params.init_duration_s = 0.2;
  StaticInitializer init(params);
  ImuSample s;
  s.accel_mps2 = Eigen::Vector3d(0, 0, 9.81);
  for (int k = 0; k < 20; ++k) {
    s.stamp_ns = test::StampAt(0.01 * k);
    init.Add(s);
    init.Add(s);  // repeated stamps are ignored
  }
  EXPECT_EQ(init.NumSamples(), 20u);
  EXPECT_FALSE(init.WindowComplete());  // 0.19 s
  s.stamp_ns = test::StampAt(0.21);
  init.Add(s);
  EXPECT_TRUE(init.WindowComplete());
  s.stamp_ns = test::StampAt(0.1);
  EXPECT_THROW(init.Add(s), InputError);
  init.Reset();
  EXPECT_EQ(init.NumSamples(), 0u);
}

}  // namespace
}  // namespace pgff

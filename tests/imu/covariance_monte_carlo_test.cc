// Monte-Carlo check that the propagated covariance matches the spread of the propagated error (gtsam's
// navigation tests do the same): many noisy IMU streams along one trajectory, each started from the truth
// perturbed by a draw from P0. One case isolates the process noise (P0 = 0: tests G and Qc), one adds a
// large initial error (tests F).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>

#include "imu_test_util.h"
#include "pgff/imu/propagation.h"

namespace pgff {
namespace {

using test::ConstantTwistTrajectory;
using test::StampAt;
using test::TruthAt;

constexpr int kRuns = 300;
constexpr double kDuration_s = 2.0;
constexpr const char* kBlockNames[] = {"rot", "pos", "vel", "bg", "ba"};

/// The estimate e such that truth = e (+) error (Boxplus inverted block by block).
NavState Perturb(const NavState& truth, const state::Vec& error) {
  NavState x = truth;
  x.R_world_imu = truth.R_world_imu * lie::ExpSO3(-error.segment<3>(state::kRot));
  x.p_world_imu -= error.segment<3>(state::kPos);
  x.v_world_imu -= error.segment<3>(state::kVel);
  x.gyro_bias -= error.segment<3>(state::kBg);
  x.accel_bias -= error.segment<3>(state::kBa);
  return x;
}

ConstantTwistTrajectory TurningAndAccelerating() {
  ConstantTwistTrajectory::Motion m;
  m.R0 = lie::RotationFromRollPitchYaw(0.1, -0.05, 0.3);
  m.omega_body_rad_s = Eigen::Vector3d(0.1, -0.2, 0.5);
  m.v0_world_mps = Eigen::Vector3d(1.0, 0.5, 0.0);
  m.a_world_mps2 = Eigen::Vector3d(0.3, -0.2, 0.05);
  return ConstantTwistTrajectory(m, -1.0, 5.0);
}

ImuParams ParamsOf(const sim::ImuPreset& preset) {
  ImuParams params;
  params.gyro_noise_density = preset.gyro_noise_density;
  params.accel_noise_density = preset.accel_noise_density;
  params.gyro_bias_random_walk = preset.gyro_bias_random_walk;
  params.accel_bias_random_walk = preset.accel_bias_random_walk;
  return params;
}

struct MonteCarloStats {
  double mean_nees = 0.0;
  std::array<double, 5> trace_ratio{};  ///< per block: trace(sampled) / trace(propagated)
};

MonteCarloStats RunMonteCarlo(const sim::ImuPreset& preset, const state::Cov& P0, const char* label) {
  const ConstantTwistTrajectory trajectory = TurningAndAccelerating();
  const ImuParams params = ParamsOf(preset);
  Rng rng(2024);
  state::Cov sampled = state::Cov::Zero(), P_end = state::Cov::Zero();
  MonteCarloStats stats;
  for (int run = 0; run < kRuns; ++run) {
    Rng imu_rng = rng.Split(static_cast<std::uint64_t>(run));
    const sim::SynthesizedImu imu =
        sim::SynthesizeImu(trajectory, preset, 200.0, 0.0, kDuration_s, test::kEpochNs, imu_rng);
    const NavState truth0 =
        TruthAt(trajectory, 0.0, imu.gyro_bias_rad_s.front(), imu.accel_bias_mps2.front());
    const state::Vec error0 = P0.isZero() ? state::Vec::Zero() : state::Vec(rng.MultivariateGaussian(P0));
    const PropagationResult r =
        Propagate(Perturb(truth0, error0), P0, imu.samples, StampAt(kDuration_s), params);
    const NavState truth1 =
        TruthAt(trajectory, kDuration_s, imu.gyro_bias_rad_s.back(), imu.accel_bias_mps2.back());
    const state::Vec e = Boxminus(truth1, r.state);
    sampled += e * e.transpose() / kRuns;
    stats.mean_nees += e.dot(r.P.ldlt().solve(e)) / kRuns;
    P_end = r.P;  // the same for every run up to its (tiny) dependence on the estimate
  }
  // P is linear in P0: the share of P0 in P_end is what a propagation from P0 = 0 lacks.
  const state::Cov P_noise =
      Propagate(TruthAt(trajectory, 0.0), state::Cov::Zero(),
                sim::SynthesizeImu(trajectory, preset, 200.0, 0.0, kDuration_s, test::kEpochNs, rng).samples,
                StampAt(kDuration_s), params)
          .P;
  std::printf("[ measure ] %s, %d runs of %.1f s: mean NEES %.3f\n", label, kRuns, kDuration_s,
              stats.mean_nees);
  for (int b = 0; b < 5; ++b) {
    const auto block = [b](const state::Cov& M) { return M.block<3, 3>(3 * b, 3 * b).trace(); };
    stats.trace_ratio[b] = block(sampled) / block(P_end);
    std::printf(
        "[ measure ]   %-3s sampled / propagated trace %.3f (propagated rms std %.3g, %.0f %% from P0)\n",
        kBlockNames[b], stats.trace_ratio[b], std::sqrt(block(P_end) / 3.0),
        std::max(0.0, 100.0 * (1.0 - block(P_noise) / block(P_end))));
  }
  return stats;
}

/// kRuns * mean NEES ~ chi^2(15 kRuns) for a consistent filter: the 99.9 % interval of the mean.
double NeesHalfWidth() {
  return 3.29 * std::sqrt(2.0 * state::kDim / kRuns);
}

TEST(CovarianceMonteCarloTest, ProcessNoiseCovarianceMatchesSampledErrors) {
  sim::ImuPreset preset = sim::ImuPresetByName("bmi088");
  const MonteCarloStats stats =
      RunMonteCarlo(preset, state::Cov::Zero(), "process noise only (bmi088, P0 = 0)");
  EXPECT_NEAR(stats.mean_nees, 15.0, NeesHalfWidth());
  for (int b = 0; b < 5; ++b) EXPECT_NEAR(stats.trace_ratio[b], 1.0, 0.2) << kBlockNames[b];
}

TEST(CovarianceMonteCarloTest, PropagatedInitialErrorMatchesSampledErrors) {
  sim::ImuPreset preset = sim::ImuPresetByName("bmi088");
  preset.gyro_noise_density *= 10.0;  // noise and initial error of similar weight in several blocks
  preset.accel_noise_density *= 10.0;
  state::Vec std_dev;
  std_dev << 0.01, 0.01, 0.02, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 3e-3, 3e-3, 3e-3, 0.03, 0.03, 0.03;
  const state::Cov P0 = std_dev.cwiseAbs2().asDiagonal();
  const MonteCarloStats stats = RunMonteCarlo(preset, P0, "initial error + 10x noise");
  EXPECT_NEAR(stats.mean_nees, 15.0, NeesHalfWidth());
  for (int b = 0; b < 5; ++b) EXPECT_NEAR(stats.trace_ratio[b], 1.0, 0.2) << kBlockNames[b];
}

}  // namespace
}  // namespace pgff

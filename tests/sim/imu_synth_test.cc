// IMU synthesis: the measurement model, noise statistics against the presets' densities, stamps, presets.
#include "pgff/sim/imu_synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "motion_test_util.h"
#include "pgff/common/error.h"
#include "pgff/sim/spline_trajectory.h"

namespace pgff::sim {
namespace {

// A body at rest, tilted, for noise statistics over long windows (cheap to evaluate).
class RestingTrajectory final : public ContinuousTrajectory {
 public:
  double StartTime() const override { return 0.0; }
  double EndTime() const override { return 5000.0; }
  BodyKinematics Evaluate(double) const override {
    BodyKinematics k;
    k.R_world_body = lie::RotationFromRollPitchYaw(0.1, -0.2, 1.0);
    k.p_world_body = Eigen::Vector3d(1, 2, 3);
    return k;
  }
};

ImuPreset WhiteNoiseOnly(ImuPreset preset) {
  preset.gyro_bias_random_walk = preset.accel_bias_random_walk = 0.0;
  preset.gyro_bias_initial_std = preset.accel_bias_initial_std = 0.0;
  return preset;
}

// Per-axis noise: noisy minus noise-free samples, gyro (which = 0) or accel (1), axis a.
std::vector<double> Noise(const SynthesizedImu& noisy, const SynthesizedImu& clean, int which, int axis) {
  std::vector<double> n(noisy.samples.size());
  for (std::size_t k = 0; k < n.size(); ++k) {
    const ImuSample &x = noisy.samples[k], &y = clean.samples[k];
    n[k] = which == 0 ? x.gyro_rad_s[axis] - y.gyro_rad_s[axis] : x.accel_mps2[axis] - y.accel_mps2[axis];
  }
  return n;
}

double Std(const std::vector<double>& x) {
  double mean = 0.0, sq = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  for (double v : x) sq += (v - mean) * (v - mean);
  return std::sqrt(sq / static_cast<double>(x.size() - 1));
}

// Allan variance with non-overlapping clusters of m samples: 1 / (2 (K - 1)) sum (mean_(k+1) - mean_k)^2.
double AllanVariance(const std::vector<double>& x, std::size_t m) {
  const std::size_t clusters = x.size() / m;
  std::vector<double> means(clusters, 0.0);
  for (std::size_t k = 0; k < clusters * m; ++k) means[k / m] += x[k] / static_cast<double>(m);
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < clusters; ++k) sum += (means[k + 1] - means[k]) * (means[k + 1] - means[k]);
  return sum / (2.0 * static_cast<double>(clusters - 1));
}

struct NoisePair {
  SynthesizedImu noisy, clean;
};
NoisePair Synthesize(const ImuPreset& preset, double rate_hz, double duration_s, std::uint64_t seed) {
  const RestingTrajectory trajectory;
  Rng rng(seed), rng_clean(seed);
  return {SynthesizeImu(trajectory, preset, rate_hz, 0.0, duration_s, 0, rng),
          SynthesizeImu(trajectory, NoiseFree(preset), rate_hz, 0.0, duration_s, 0, rng_clean)};
}

TEST(ImuSynthesis, WhiteNoiseStdMatchesDensityTimesSqrtRate) {
  constexpr double kRateHz = 200.0;
  std::uint64_t seed = 21;
  for (const ImuPreset& preset : ImuPresets()) {
    const NoisePair imu = Synthesize(WhiteNoiseOnly(preset), kRateHz, 100.0, seed++);
    const double expected[2] = {preset.gyro_noise_density * std::sqrt(kRateHz),
                                preset.accel_noise_density * std::sqrt(kRateHz)};
    for (int which = 0; which < 2; ++which) {
      for (int axis = 0; axis < 3; ++axis) {
        const double ratio = Std(Noise(imu.noisy, imu.clean, which, axis)) / expected[which];
        std::printf("[%s] %s axis %d: sample std / (density sqrt(rate)) = %.4f\n", preset.name.c_str(),
                    which == 0 ? "gyro " : "accel", axis, ratio);
        EXPECT_NEAR(ratio, 1.0, 0.1) << preset.name;
      }
    }
  }
}

// The Allan deviation of white noise of density N is N / sqrt(tau). 1500 clusters of tau = 1 s per axis,
// pooled over 3 axes, give a relative standard error of 1 / sqrt(2 * 4500) ~ 1%, so 10% is ~9 sigma:
// the test fails for a wrong scale (e.g. density / sqrt(rate), or sqrt(dt) for white noise), not by chance.
TEST(ImuSynthesis, AllanDeviationAtOneSecondMatchesDensity) {
  constexpr double kRateHz = 200.0, kTauS = 1.0;
  std::uint64_t seed = 5;
  for (const ImuPreset& preset : ImuPresets()) {
    const NoisePair imu = Synthesize(WhiteNoiseOnly(preset), kRateHz, 1500.0, seed++);
    const double density[2] = {preset.gyro_noise_density, preset.accel_noise_density};
    for (int which = 0; which < 2; ++which) {
      double avar = 0.0;
      for (int axis = 0; axis < 3; ++axis) {
        avar += AllanVariance(Noise(imu.noisy, imu.clean, which, axis),
                              static_cast<std::size_t>(kRateHz * kTauS)) /
                3.0;
      }
      const double ratio = std::sqrt(avar) / (density[which] / std::sqrt(kTauS));
      std::printf("[%s] %s Allan deviation(1 s) / (density / sqrt(1 s)) = %.4f\n", preset.name.c_str(),
                  which == 0 ? "gyro " : "accel", ratio);
      EXPECT_NEAR(ratio, 1.0, 0.1) << preset.name;
    }
  }
}

TEST(ImuSynthesis, BiasRandomWalkIncrementsMatchAndEnterTheMeasurements) {
  constexpr double kRateHz = 200.0;
  std::uint64_t seed = 8;
  for (const ImuPreset& base : ImuPresets()) {
    ImuPreset preset = NoiseFree(base);  // bias walk only, so noisy - clean is exactly the bias
    preset.gyro_bias_random_walk = base.gyro_bias_random_walk;
    preset.accel_bias_random_walk = base.accel_bias_random_walk;
    const NoisePair imu = Synthesize(preset, kRateHz, 100.0, seed++);
    const std::vector<Eigen::Vector3d>* biases[2] = {&imu.noisy.gyro_bias_rad_s, &imu.noisy.accel_bias_mps2};
    const double walk[2] = {base.gyro_bias_random_walk, base.accel_bias_random_walk};
    for (int which = 0; which < 2; ++which) {
      const std::vector<double> measured = Noise(imu.noisy, imu.clean, which, 0);
      std::vector<double> increments;
      for (std::size_t k = 1; k < biases[which]->size(); ++k) {
        increments.push_back((*biases[which])[k].x() - (*biases[which])[k - 1].x());
        ASSERT_NEAR(measured[k], (*biases[which])[k].x(), 1e-12);
      }
      const double ratio = Std(increments) / (walk[which] * std::sqrt(1.0 / kRateHz));
      std::printf("[%s] %s bias increment std / (rw sqrt(dt)) = %.4f\n", base.name.c_str(),
                  which == 0 ? "gyro " : "accel", ratio);
      EXPECT_NEAR(ratio, 1.0, 0.1) << base.name;
    }
  }
}

TEST(ImuSynthesis, InitialBiasStdMatchesPreset) {
  const ImuPreset preset = ImuPresetByName("bmi088");
  const RestingTrajectory trajectory;
  std::vector<double> gyro, accel;
  for (std::uint64_t seed = 0; seed < 3000; ++seed) {
    Rng rng(seed);
    const SynthesizedImu imu = SynthesizeImu(trajectory, preset, 100.0, 0.0, 0.0, 0, rng);
    gyro.push_back(imu.gyro_bias_rad_s.front().y());
    accel.push_back(imu.accel_bias_mps2.front().z());
  }
  EXPECT_NEAR(Std(gyro) / preset.gyro_bias_initial_std, 1.0, 0.1);
  EXPECT_NEAR(Std(accel) / preset.accel_bias_initial_std, 1.0, 0.1);
}

TEST(ImuSynthesis, NoiseFreeMeasuresAngularVelocityAndSpecificForce) {
  Rng route_rng(2);
  const SplineTrajectory trajectory =
      SplineTrajectory::FromRoute(test::WalkingRoute(), RouteTrajectoryParams::Walking(), route_rng);
  Rng rng(3);
  const SynthesizedImu imu =
      SynthesizeImu(trajectory, NoiseFree(ImuPresetByName("3dm-gx3-25")), 100.0, 0.0, 30.0, 0, rng);
  ASSERT_EQ(imu.samples.size(), 3001u);
  EXPECT_NEAR(imu.samples.front().accel_mps2.norm(), 9.81, 1e-12);  // at rest: |f| = g
  EXPECT_GT(imu.samples.front().accel_mps2.z(), 9.7);               // upwards in a near-level body
  for (const ImuSample& s : imu.samples) {
    const BodyKinematics k = trajectory.Evaluate(NsToSeconds(s.stamp_ns));
    EXPECT_EQ(s.gyro_rad_s, k.omega_body);
    EXPECT_EQ(s.accel_mps2, k.R_world_body.transpose() * (k.a_world_body + Eigen::Vector3d(0, 0, 9.81)));
  }
  Rng rest_rng(3);
  const SynthesizedImu tilted = SynthesizeImu(RestingTrajectory(), NoiseFree(ImuPresetByName("bmi088")),
                                              100.0, 0.0, 0.0, 0, rest_rng, 9.8);
  const Eigen::Vector3d expected =
      RestingTrajectory().Evaluate(0).R_world_body.transpose() * Eigen::Vector3d(0, 0, 9.8);
  EXPECT_LT((tilted.samples.front().accel_mps2 - expected).norm(), 1e-12);
}

TEST(ImuSynthesis, StampsAreNanosecondsFromTheSequenceStart) {
  const TimeNs start_ns = 1'600'000'000'000'000'000;
  Rng rng(1);
  const SynthesizedImu imu =
      SynthesizeImu(RestingTrajectory(), ImuPresetByName("bmi088"), 200.0, 1.0, 2.0, start_ns, rng);
  ASSERT_EQ(imu.samples.size(), 201u);
  for (std::size_t k = 0; k < imu.samples.size(); ++k) {
    EXPECT_EQ(imu.samples[k].stamp_ns, start_ns + kNsPerSecond + static_cast<TimeNs>(k) * 5'000'000);
  }
  const SynthesizedImu odd =
      SynthesizeImu(RestingTrajectory(), ImuPresetByName("bmi088"), 300.0, 0.0, 1.0, 0, rng);
  ASSERT_EQ(odd.samples.size(), 301u);
  EXPECT_EQ(odd.samples.back().stamp_ns, kNsPerSecond);  // no drift from rounding 1/300 s
}

TEST(ImuSynthesis, SameSeedGivesIdenticalSamples) {
  const ImuPreset preset = ImuPresetByName("3dm-gx3-25");
  Rng a(42), b(42), c(43);
  const SynthesizedImu x = SynthesizeImu(RestingTrajectory(), preset, 200.0, 0.0, 5.0, 0, a);
  const SynthesizedImu y = SynthesizeImu(RestingTrajectory(), preset, 200.0, 0.0, 5.0, 0, b);
  const SynthesizedImu z = SynthesizeImu(RestingTrajectory(), preset, 200.0, 0.0, 5.0, 0, c);
  for (std::size_t k = 0; k < x.samples.size(); ++k) {
    ASSERT_EQ(x.samples[k].stamp_ns, y.samples[k].stamp_ns);
    ASSERT_EQ(x.samples[k].gyro_rad_s, y.samples[k].gyro_rad_s);
    ASSERT_EQ(x.samples[k].accel_mps2, y.samples[k].accel_mps2);
    ASSERT_EQ(x.gyro_bias_rad_s[k], y.gyro_bias_rad_s[k]);
    ASSERT_EQ(x.accel_bias_mps2[k], y.accel_bias_mps2[k]);
  }
  EXPECT_NE(x.samples[10].gyro_rad_s, z.samples[10].gyro_rad_s);
}

TEST(ImuPresets, DatasheetDensitiesInSiUnitsAndUnknownNamesListed) {
  EXPECT_NEAR(ImuPresetByName("3dm-gx3-25").gyro_noise_density, 5.24e-4, 1e-6);
  EXPECT_NEAR(ImuPresetByName("3dm-gx3-25").accel_noise_density, 7.85e-4, 1e-6);
  EXPECT_DOUBLE_EQ(ImuPresetByName("automotive-ins").gyro_noise_density, 5.8e-5);
  EXPECT_DOUBLE_EQ(ImuPresetByName("bmi088").accel_noise_density, 1.72e-3);
  for (const ImuPreset& p : ImuPresets()) {
    EXPECT_GE(p.rate_hz, 100.0);
    EXPECT_LE(p.rate_hz, 400.0);
  }
  try {
    ImuPresetByName("adis16448");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown IMU preset 'adis16448' (known: 3dm-gx3-25, automotive-ins, bmi088)");
  }
}

}  // namespace
}  // namespace pgff::sim

#include "pgff/sim/imu_synth.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pgff/common/error.h"

namespace pgff::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMicroG = 9.80665e-6;  // m/s^2

// Noise densities marked "datasheet" are the manufacturer's typical values; bias random walks are not
// given by datasheets and are typical values for the class (of the order of the in-run bias stability
// over ~100 s); initial biases are typical residuals after factory calibration, well inside the
// datasheets' worst-case offsets.
std::vector<ImuPreset> MakePresets() {
  std::vector<ImuPreset> presets;
  // MicroStrain 3DM-GX3-25 (NCLT's MS25). Datasheet: gyro 0.03 deg/s/sqrt(Hz), accel 80 ug/sqrt(Hz),
  // in-run bias stability 18 deg/h (8.7e-5 rad/s) and 0.04 mg. Output up to 1 kHz; 100 Hz here.
  presets.push_back({.name = "3dm-gx3-25",
                     .gyro_noise_density = 0.03 * kDegToRad,  // 5.24e-4 rad/s/sqrt(Hz)
                     .accel_noise_density = 80.0 * kMicroG,   // 7.85e-4 m/s^2/sqrt(Hz)
                     .gyro_bias_random_walk = 8.7e-6,
                     .accel_bias_random_walk = 4.0e-5,
                     .gyro_bias_initial_std = 2.0e-3,
                     .accel_bias_initial_std = 2.0e-2,
                     .rate_hz = 100.0});
  // GNSS/INS of the OXTS RT3000 class (KITTI). Datasheet: gyro angular random walk 0.2 deg/sqrt(h)
  // (5.8e-5 rad/s/sqrt(Hz)). Typical: accel 1e-3 m/s^2/sqrt(Hz), small bias walks (navigation-grade
  // bias stability of a few deg/h and a few ug). KITTI logs it at 100 Hz.
  presets.push_back({.name = "automotive-ins",
                     .gyro_noise_density = 5.8e-5,
                     .accel_noise_density = 1.0e-3,
                     .gyro_bias_random_walk = 1.0e-6,
                     .accel_bias_random_walk = 1.0e-5,
                     .gyro_bias_initial_std = 1.0e-4,
                     .accel_bias_initial_std = 2.0e-3,
                     .rate_hz = 100.0});
  // Bosch BMI088 MEMS. Datasheet: gyro 0.014 deg/s/sqrt(Hz) (2.44e-4 rad/s/sqrt(Hz)), accel 175 ug/sqrt(Hz)
  // (1.72e-3 m/s^2/sqrt(Hz)). Typical consumer-MEMS bias walks. Output data rates 100 Hz - 2 kHz.
  presets.push_back({.name = "bmi088",
                     .gyro_noise_density = 2.44e-4,
                     .accel_noise_density = 1.72e-3,
                     .gyro_bias_random_walk = 2.0e-5,
                     .accel_bias_random_walk = 2.0e-4,
                     .gyro_bias_initial_std = 5.0e-3,
                     .accel_bias_initial_std = 5.0e-2,
                     .rate_hz = 200.0});
  return presets;
}

Eigen::Vector3d GaussianVector3(Rng& rng, double stddev) {
  const double x = rng.Gaussian(), y = rng.Gaussian(), z = rng.Gaussian();
  return stddev * Eigen::Vector3d(x, y, z);
}

}  // namespace

const std::vector<ImuPreset>& ImuPresets() {
  static const std::vector<ImuPreset> presets = MakePresets();
  return presets;
}

ImuPreset ImuPresetByName(std::string_view name) {
  std::vector<std::string> names;
  for (const ImuPreset& preset : ImuPresets()) {
    if (preset.name == name) return preset;
    names.push_back(preset.name);
  }
  throw InputError(fmt::format("unknown IMU preset '{}' (known: {})", name, fmt::join(names, ", ")));
}

ImuPreset NoiseFree(ImuPreset preset) {
  preset.name += "-noise-free";
  preset.gyro_noise_density = preset.accel_noise_density = 0.0;
  preset.gyro_bias_random_walk = preset.accel_bias_random_walk = 0.0;
  preset.gyro_bias_initial_std = preset.accel_bias_initial_std = 0.0;
  return preset;
}

SynthesizedImu SynthesizeImu(const ContinuousTrajectory& trajectory, const ImuPreset& preset, double rate_hz,
                             double t0_s, double t1_s, TimeNs sequence_start_ns, Rng& rng,
                             double gravity_mps2) {
  PGFF_CHECK(rate_hz >= 100.0 && rate_hz <= 400.0, "IMU rate must be in [100, 400] Hz (got {})", rate_hz);
  PGFF_CHECK(t0_s >= trajectory.StartTime() - 1e-9 && t1_s <= trajectory.EndTime() + 1e-9 && t0_s <= t1_s,
             "IMU window [{}, {}] s outside the trajectory [{}, {}] s", t0_s, t1_s, trajectory.StartTime(),
             trajectory.EndTime());
  const Eigen::Vector3d g_world(0.0, 0.0, -gravity_mps2);
  const double white_gyro = preset.gyro_noise_density * std::sqrt(rate_hz);
  const double white_accel = preset.accel_noise_density * std::sqrt(rate_hz);
  const double walk_gyro = preset.gyro_bias_random_walk / std::sqrt(rate_hz);  // rw sqrt(dt)
  const double walk_accel = preset.accel_bias_random_walk / std::sqrt(rate_hz);
  Eigen::Vector3d b_g = GaussianVector3(rng, preset.gyro_bias_initial_std);
  Eigen::Vector3d b_a = GaussianVector3(rng, preset.accel_bias_initial_std);

  const TimeNs first_ns = SecondsToNs(t0_s);
  const auto count = static_cast<std::size_t>(std::floor((t1_s - t0_s) * rate_hz + 1e-9)) + 1;
  SynthesizedImu out;
  out.samples.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const TimeNs t_ns = first_ns + static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / rate_hz));
    const BodyKinematics body = trajectory.Evaluate(std::min(NsToSeconds(t_ns), trajectory.EndTime()));
    ImuSample sample;
    sample.stamp_ns = sequence_start_ns + t_ns;
    sample.gyro_rad_s = body.omega_body + b_g + GaussianVector3(rng, white_gyro);
    sample.accel_mps2 = body.R_world_body.transpose() * (body.a_world_body - g_world) + b_a +
                        GaussianVector3(rng, white_accel);
    out.samples.push_back(sample);
    out.gyro_bias_rad_s.push_back(b_g);
    out.accel_bias_mps2.push_back(b_a);
    b_g += GaussianVector3(rng, walk_gyro);
    b_a += GaussianVector3(rng, walk_accel);
  }
  return out;
}

}  // namespace pgff::sim

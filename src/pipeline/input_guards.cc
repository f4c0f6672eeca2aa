// Sensor values that no real sensor gives are dropped before they reach the filter (issue 25).
#include <algorithm>

#include "run_steps.h"

namespace pgff::pipeline {

std::size_t DropImplausibleImuSamples(ImuSamples& samples) {
  const auto implausible = [](const ImuSample& s) {
    // Written so that NaN fails the comparison and is dropped too.
    return !(s.accel_mps2.cwiseAbs().maxCoeff() <= kMaxPlausibleAccelMps2) ||
           !(s.gyro_rad_s.cwiseAbs().maxCoeff() <= kMaxPlausibleGyroRadS);
  };
  const auto end = std::remove_if(samples.begin(), samples.end(), implausible);
  const auto dropped = static_cast<std::size_t>(samples.end() - end);
  samples.erase(end, samples.end());
  return dropped;
}

}  // namespace pgff::pipeline

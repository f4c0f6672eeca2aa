// The PGFF diagnostics of one frame (N_eff, particles, mean S/C/w), filled by a PointWeighting.
#pragma once

#include <limits>

namespace pgff {

/// What a weighting reports about one frame: the PGFF part of the odometry's FrameDiagnostics (the
/// frames.csv row), declared here so that features stays below odometry in the module graph.
struct WeightingDiagnostics {
  static constexpr double kNotApplicable = std::numeric_limits<double>::quiet_NaN();

  double n_eff = kNotApplicable;
  double max_particle_weight = kNotApplicable;
  bool resampled = false;
  int num_particles = 0;
  double share_evaluated = kNotApplicable;
  double mean_surprise = kNotApplicable;
  double mean_consensus = kNotApplicable;
  double mean_weight = kNotApplicable;
  /// Why the weights fell back (e.g. "consensus fallback"), empty otherwise.
  const char* note = "";
};

}  // namespace pgff

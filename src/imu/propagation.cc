#include "pgff/imu/propagation.h"

#include <algorithm>

#include "pgff/common/error.h"
#include "pgff/lie/so3.h"

namespace pgff {
namespace {

/// An instant where a step starts or ends, with the (interpolated) measured input there.
struct Knot {
  TimeNs stamp_ns = 0;
  ImuInput input;
};

void CheckOrdered(const ImuSamples& samples) {
  for (std::size_t k = 1; k < samples.size(); ++k) {
    if (samples[k].stamp_ns < samples[k - 1].stamp_ns) {
      throw InputError(fmt::format("IMU sample {} (stamp {} ns) is older than sample {} (stamp {} ns)", k,
                                   samples[k].stamp_ns, k - 1, samples[k - 1].stamp_ns));
    }
  }
}

ImuInput InputOf(const ImuSample& s, double accel_scale) {
  return {s.gyro_rad_s, accel_scale * s.accel_mps2};
}

/// Linear interpolation of the input between samples a and b at t, held constant outside [a, b].
ImuInput Interpolate(const ImuSample& a, const ImuSample& b, TimeNs t_ns, double accel_scale) {
  if (t_ns <= a.stamp_ns || b.stamp_ns <= a.stamp_ns) return InputOf(a, accel_scale);
  if (t_ns >= b.stamp_ns) return InputOf(b, accel_scale);
  const double s = static_cast<double>(t_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  return {(1.0 - s) * a.gyro_rad_s + s * b.gyro_rad_s,
          accel_scale * ((1.0 - s) * a.accel_mps2 + s * b.accel_mps2)};
}

void RecordGap(double gap_s, const ImuParams& params, PropagationResult& out) {
  out.longest_gap_s = std::max(out.longest_gap_s, gap_s);
  if (gap_s > params.max_gap_s) ++out.gaps;
}

/// The knots of [t0, t1] from samples[first..last] (the bracketing range), filling the sample statistics.
std::vector<Knot> BuildKnots(const ImuSamples& samples, std::size_t first, std::size_t last, TimeNs t0,
                             TimeNs t1, const ImuParams& params, PropagationResult& out) {
  const double scale = params.accel_scale;
  std::vector<Knot> knots;
  knots.push_back({t0, Interpolate(samples[first], samples[std::min(first + 1, last)], t0, scale)});
  for (std::size_t k = first; k <= last; ++k) {
    const ImuSample& s = samples[k];
    if (k > first && s.stamp_ns == samples[k - 1].stamp_ns) {
      ++out.duplicates_skipped;
      continue;
    }
    ++out.samples_used;
    if (k > first) RecordGap(NsToSeconds(s.stamp_ns - samples[k - 1].stamp_ns), params, out);
    if (s.stamp_ns > t0 && s.stamp_ns < t1) knots.push_back({s.stamp_ns, InputOf(s, scale)});
  }
  if (t1 > t0) {
    knots.push_back({t1, Interpolate(samples[std::max(last, first + 1) - 1], samples[last], t1, scale)});
  }
  // No sample brackets an end: the nearest sample is held there.
  const double head_s = NsToSeconds(std::max<TimeNs>(0, std::min(samples[first].stamp_ns, t1) - t0));
  const double tail_s = NsToSeconds(std::max<TimeNs>(0, t1 - std::max(samples[last].stamp_ns, t0)));
  for (double s : {head_s, tail_s}) {
    if (s > 0.0) RecordGap(s, params, out);
  }
  out.extrapolated_s = head_s + tail_s;
  return knots;
}

ImuPoseSample PoseSampleOf(const NavState& x, const ImuInput& u, double dt_s) {
  return {x.stamp_ns,
          x.R_world_imu,
          x.p_world_imu,
          x.v_world_imu,
          StepWorldAcceleration(x, u, dt_s),
          u.gyro_rad_s - x.gyro_bias};
}

}  // namespace

Eigen::Isometry3d PoseAt(const ImuPoseSample& pose, TimeNs t_ns) {
  const double tau = NsToSeconds(t_ns - pose.stamp_ns);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = pose.R_world_imu * lie::ExpSO3(tau * pose.omega_imu_rad_s);
  T.translation() = pose.p_world_imu + tau * pose.v_world_imu + 0.5 * tau * tau * pose.acc_world_mps2;
  return T;
}

PropagationResult Propagate(const NavState& start, const state::Cov& P, const ImuSamples& samples,
                            TimeNs t_end_ns, const ImuParams& params) {
  PGFF_CHECK(t_end_ns >= start.stamp_ns, "propagation back in time: {} -> {} ns", start.stamp_ns, t_end_ns);
  if (samples.empty()) {
    throw InputError(fmt::format("no IMU samples to propagate from {} to {} ns", start.stamp_ns, t_end_ns));
  }
  CheckOrdered(samples);
  auto by_stamp = [](TimeNs t, const ImuSample& s) { return t < s.stamp_ns; };
  const auto after_start = std::upper_bound(samples.begin(), samples.end(), start.stamp_ns, by_stamp);
  const std::size_t first = after_start == samples.begin() ? 0 : (after_start - samples.begin()) - 1;
  const auto at_end = std::lower_bound(samples.begin() + first, samples.end(), t_end_ns,
                                       [](const ImuSample& s, TimeNs t) { return s.stamp_ns < t; });
  const std::size_t last = at_end == samples.end() ? samples.size() - 1 : at_end - samples.begin();

  PropagationResult out;
  const std::vector<Knot> knots = BuildKnots(samples, first, last, start.stamp_ns, t_end_ns, params, out);
  const noise::Cov Qc = ContinuousNoiseCovariance(params);
  NavState x = start;
  state::Cov P_x = P;
  ImuInput u = knots.front().input;
  double dt_s = 0.0;
  out.poses.reserve(knots.size());
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    // Mid-point input of the step (FAST-LIO2: 0.5 (head + tail)).
    u.gyro_rad_s = 0.5 * (knots[i].input.gyro_rad_s + knots[i + 1].input.gyro_rad_s);
    u.accel_mps2 = 0.5 * (knots[i].input.accel_mps2 + knots[i + 1].input.accel_mps2);
    dt_s = NsToSeconds(knots[i + 1].stamp_ns - knots[i].stamp_ns);
    out.poses.push_back(PoseSampleOf(x, u, dt_s));
    PropagateStep(x, P_x, u, dt_s, Qc);
    x.stamp_ns = knots[i + 1].stamp_ns;
  }
  out.poses.push_back(PoseSampleOf(x, u, dt_s));
  out.state = x;
  out.P = P_x;
  return out;
}

}  // namespace pgff

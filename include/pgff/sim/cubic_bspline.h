// Uniform cubic B-spline curves in R^3: C2 in t, with exact first and second derivatives, and the two
// ways the simulator builds them from samples (Schoenberg quasi-interpolation and penalised least squares).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pgff::sim {

/// Value and exact time derivatives of a curve at one instant.
struct CurvePoint {
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  Eigen::Vector3d first = Eigen::Vector3d::Zero();   ///< d/dt, unit / s
  Eigen::Vector3d second = Eigen::Vector3d::Zero();  ///< d^2/dt^2, unit / s^2
};

/// x(t) = sum_i B((t - tau_i) / dt) c_i with the uniform cubic B-spline kernel B and control point c_i
/// attached to time tau_i = first_control_time_s + i * dt. On [tau_i, tau_(i+1)] the curve depends on
/// c_(i-1) .. c_(i+2) only, so it is defined on [tau_1, tau_(n-2)] (n control points). The second
/// derivative is piecewise linear (the second differences of the control points at the knots), hence
/// continuous; the third jumps at the knots.
class UniformCubicBSpline {
 public:
  UniformCubicBSpline() = default;
  /// Needs at least 4 control points and knot_spacing_s > 0.
  UniformCubicBSpline(double first_control_time_s, double knot_spacing_s,
                      std::vector<Eigen::Vector3d> control_points);

  /// First and last instants where the curve is defined.
  double StartTime() const { return first_control_time_s_ + knot_spacing_s_; }
  double EndTime() const;
  double KnotSpacing() const { return knot_spacing_s_; }
  /// Time of knot k (k = 0 at StartTime()).
  double KnotTime(int k) const { return StartTime() + k * knot_spacing_s_; }
  int NumSegments() const { return static_cast<int>(control_points_.size()) - 3; }
  const std::vector<Eigen::Vector3d>& ControlPoints() const { return control_points_; }

  /// Value and derivatives at t, clamped to [StartTime(), EndTime()].
  CurvePoint Evaluate(double t_s) const;

 private:
  double first_control_time_s_ = 0.0;
  double knot_spacing_s_ = 1.0;
  std::vector<Eigen::Vector3d> control_points_;
};

/// Schoenberg's variation-diminishing spline: the control points are the samples themselves,
/// samples[i] taken at first_sample_time_s + i * dt. Not interpolating (the error is ~ x'' dt^2 / 6),
/// but it keeps what the sampled motion guarantees: where four consecutive samples are equal the curve is
/// exactly constant, and |x''(t)| never exceeds max |x''| of the sampled function (second differences are
/// averages of x'').
UniformCubicBSpline SchoenbergSpline(double first_sample_time_s, double knot_spacing_s,
                                     std::vector<Eigen::Vector3d> samples);

/// Penalised least squares (a P-spline, Eilers & Marx 1996): control points minimising
///   sum_k |x(t_k) - y_k|^2 + smoothing_weight * sum_i |c_(i-1) - 2 c_i + c_(i+1)|^2
/// over knots covering [times.front(), times.back()]. times must increase; smoothing_weight > 0 keeps the
/// system regular when knots are denser than samples.
UniformCubicBSpline FitCubicBSpline(const std::vector<double>& times_s,
                                    const std::vector<Eigen::Vector3d>& values, double knot_spacing_s,
                                    double smoothing_weight);

}  // namespace pgff::sim

#include "pgff/sim/cubic_bspline.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "pgff/common/error.h"

namespace pgff::sim {
namespace {

// Uniform cubic B-spline basis on one segment, u in [0, 1], weights of c_(i-1) .. c_(i+2)
// (the rows of the standard basis matrix 1/6 [1 4 1 0; -3 0 3 0; 3 -6 3 0; -1 3 -3 1] applied to u^k).
std::array<double, 4> Basis(double u) {
  const double v = 1.0 - u;
  return {v * v * v / 6.0, (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0,
          (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) / 6.0, u * u * u / 6.0};
}
std::array<double, 4> BasisFirst(double u) {
  const double v = 1.0 - u;
  return {-0.5 * v * v, 1.5 * u * u - 2.0 * u, -1.5 * u * u + u + 0.5, 0.5 * u * u};
}
std::array<double, 4> BasisSecond(double u) {
  return {1.0 - u, 3.0 * u - 2.0, 1.0 - 3.0 * u, u};
}

// Segment index i (curve on [tau_i, tau_(i+1)] uses c_(i-1) .. c_(i+2)) and local parameter u.
void Locate(double t_s, double first_control_time_s, double dt, int num_controls, int* i, double* u) {
  const double x = (t_s - first_control_time_s) / dt;
  *i = std::clamp(static_cast<int>(std::floor(x)), 1, num_controls - 3);
  *u = std::clamp(x - *i, 0.0, 1.0);
}

}  // namespace

UniformCubicBSpline::UniformCubicBSpline(double first_control_time_s, double knot_spacing_s,
                                         std::vector<Eigen::Vector3d> control_points)
    : first_control_time_s_(first_control_time_s),
      knot_spacing_s_(knot_spacing_s),
      control_points_(std::move(control_points)) {
  PGFF_CHECK(control_points_.size() >= 4, "a cubic B-spline needs >= 4 control points (got {})",
             control_points_.size());
  PGFF_CHECK(knot_spacing_s_ > 0.0, "knot spacing must be > 0 (got {})", knot_spacing_s_);
}

double UniformCubicBSpline::EndTime() const {
  return first_control_time_s_ + static_cast<double>(control_points_.size() - 2) * knot_spacing_s_;
}

CurvePoint UniformCubicBSpline::Evaluate(double t_s) const {
  int i = 0;
  double u = 0.0;
  Locate(t_s, first_control_time_s_, knot_spacing_s_, static_cast<int>(control_points_.size()), &i, &u);
  const std::array<double, 4> b0 = Basis(u), b1 = BasisFirst(u), b2 = BasisSecond(u);
  CurvePoint point;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& c = control_points_[static_cast<std::size_t>(i - 1 + k)];
    point.value += b0[k] * c;
    point.first += b1[k] * c;
    point.second += b2[k] * c;
  }
  point.first /= knot_spacing_s_;
  point.second /= knot_spacing_s_ * knot_spacing_s_;
  return point;
}

UniformCubicBSpline SchoenbergSpline(double first_sample_time_s, double knot_spacing_s,
                                     std::vector<Eigen::Vector3d> samples) {
  return UniformCubicBSpline(first_sample_time_s, knot_spacing_s, std::move(samples));
}

UniformCubicBSpline FitCubicBSpline(const std::vector<double>& times_s,
                                    const std::vector<Eigen::Vector3d>& values, double knot_spacing_s,
                                    double smoothing_weight) {
  PGFF_CHECK(times_s.size() == values.size() && times_s.size() >= 2, "need >= 2 samples with one time each");
  PGFF_CHECK(smoothing_weight > 0.0, "smoothing_weight must be > 0 (got {})", smoothing_weight);
  const double t_first = times_s.front();
  const double span_s = times_s.back() - t_first;
  const int num_segments = std::max(1, static_cast<int>(std::ceil(span_s / knot_spacing_s - 1e-9)));
  const int n = num_segments + 3;
  const double first_control_time_s = t_first - knot_spacing_s;

  // Normal equations (B^T B + w D^T D) C = B^T Y; B has 4 entries per row, D is the second difference.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 3);
  for (std::size_t k = 0; k < times_s.size(); ++k) {
    int i = 0;
    double u = 0.0;
    Locate(times_s[k], first_control_time_s, knot_spacing_s, n, &i, &u);
    const std::array<double, 4> b = Basis(u);
    for (int r = 0; r < 4; ++r) {
      rhs.row(i - 1 + r) += b[r] * values[k].transpose();
      for (int c = 0; c < 4; ++c) entries.emplace_back(i - 1 + r, i - 1 + c, b[r] * b[c]);
    }
  }
  const std::array<double, 3> d = {1.0, -2.0, 1.0};
  for (int j = 0; j + 2 < n; ++j) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) entries.emplace_back(j + r, j + c, smoothing_weight * d[r] * d[c]);
    }
  }
  Eigen::SparseMatrix<double> normal(n, n);
  normal.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  PGFF_CHECK(solver.info() == Eigen::Success, "B-spline normal equations are singular");
  const Eigen::MatrixXd solution = solver.solve(rhs);

  std::vector<Eigen::Vector3d> control_points(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) control_points[static_cast<std::size_t>(i)] = solution.row(i).transpose();
  return UniformCubicBSpline(first_control_time_s, knot_spacing_s, std::move(control_points));
}

}  // namespace pgff::sim

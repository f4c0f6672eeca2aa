// Shared helpers for the lie property tests: seeded random group elements and central differences.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "pgff/common/rng.h"
#include "pgff/lie/se3.h"

namespace pgff::lie::test {

inline constexpr double kPi = std::numbers::pi;

/// Tolerance of a well-conditioned round trip: a few dozen roundings of O(1) values (eps ~ 2.2e-16).
inline constexpr double kRoundTripTol = 1e-12;
/// Central differences with step kStep: truncation h^2 |f'''| / 6 ~ 2e-11 and rounding eps / h ~ 2e-11 for
/// O(1) derivatives, with a ~100x margin. A wrong Jacobian coefficient is off by O(theta^2), far above it.
inline constexpr double kStep = 1e-5;
inline constexpr double kNumericTol = 1e-8;

/// Uniform direction on the unit sphere.
inline Eigen::Vector3d RandomUnitVector(Rng& rng) {
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  } while (v.norm() < 1e-3);
  return v.normalized();
}

/// Rotation vector with a uniform direction and an angle uniform in [min_angle, max_angle) rad.
inline Eigen::Vector3d RandomRotationVector(Rng& rng, double min_angle, double max_angle) {
  return rng.Uniform(min_angle, max_angle) * RandomUnitVector(rng);
}

/// Uniformly distributed rotation (normalised Gaussian quaternion), independent of ExpSO3.
inline Eigen::Matrix3d RandomRotation(Rng& rng) {
  Eigen::Quaterniond q(rng.Gaussian(), rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  return q.normalized().toRotationMatrix();
}

/// Twist [rho; phi] with |rho| up to max_translation_m and |phi| in [0, max_angle).
inline Vector6d RandomTwist(Rng& rng, double max_translation_m, double max_angle) {
  Vector6d xi;
  xi << rng.Uniform(0.0, max_translation_m) * RandomUnitVector(rng),
      RandomRotationVector(rng, 0.0, max_angle);
  return xi;
}

/// Uniform rotation with a translation of up to max_translation_m per axis.
inline Eigen::Isometry3d RandomPose(Rng& rng, double max_translation_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RandomRotation(rng);
  T.translation() =
      max_translation_m * Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
  return T;
}

/// Passes when the largest absolute entry of a - b is at most tol; otherwise prints both and the gap.
template <typename A, typename B>
::testing::AssertionResult AllNear(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol) {
  const double gap = (a - b).cwiseAbs().maxCoeff();
  if (gap <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a - b| = " << gap << " > " << tol << "\na =\n"
                                       << a << "\nb =\n"
                                       << b;
}

/// Jacobian of f: R^N -> R^N at 0 by central differences, column k = (f(h e_k) - f(-h e_k)) / 2h.
template <int N, typename Function>
Eigen::Matrix<double, N, N> NumericJacobian(const Function& f, double h = kStep) {
  Eigen::Matrix<double, N, N> J;
  for (int k = 0; k < N; ++k) {
    const Eigen::Matrix<double, N, 1> d = h * Eigen::Matrix<double, N, 1>::Unit(k);
    J.col(k) = (f(d) - f(-d)) / (2.0 * h);
  }
  return J;
}

}  // namespace pgff::lie::test

#include "pgff/lie/so3.h"

#include <cmath>

#include "pgff/common/error.h"

namespace pgff::lie {

namespace {

// Below this angle (rad) the closed forms are replaced by Taylor series through theta^4: the truncation
// error is O(theta^6) < 1e-18, while the closed forms lose ~eps / theta^2 to cancellation.
constexpr double kSeriesAngle = 1e-3;
// Above pi - acos(0.7) ~ 2.35 rad LogSO3 takes the axis from the symmetric part of R: the antisymmetric part
// is sin(theta) * axis, whose direction error grows like eps / sin(theta) as theta -> pi.
constexpr double kNearPiCos = -0.7;
// |cos(pitch)| below which RollPitchYawFromRotation treats R as gimbal-locked. sqrt(eps) balances the
// O(cos) error of the locked formula against the O(eps / cos) error of the generic one (both ~1e-8).
constexpr double kGimbalLockCosPitch = 1e-8;

/// sin(theta) / theta.
double SinOverAngle(double theta) {
  const double t2 = theta * theta;
  if (theta < kSeriesAngle) return 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
  return std::sin(theta) / theta;
}

/// (1 - cos(theta)) / theta^2, written as 2 sin^2(theta/2) / theta^2 to avoid cancellation.
double OneMinusCosOverAngle2(double theta) {
  const double t2 = theta * theta;
  if (theta < kSeriesAngle) return 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
  const double s = std::sin(0.5 * theta);
  return 2.0 * s * s / t2;
}

/// (theta - sin(theta)) / theta^3.
double AngleMinusSinOverAngle3(double theta) {
  const double t2 = theta * theta;
  if (theta < kSeriesAngle) return 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  return (theta - std::sin(theta)) / (t2 * theta);
}

/// 1/theta^2 - (1 + cos(theta)) / (2 theta sin(theta)), the Phi^2 coefficient of Jr^-1. (1 + cos) / sin is
/// written as cot(theta/2) so the value stays finite at theta = pi.
double JacobianInverseCoefficient(double theta) {
  const double t2 = theta * theta;
  if (theta < kSeriesAngle) return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  const double half = 0.5 * theta;
  return 1.0 / t2 - std::cos(half) / (2.0 * theta * std::sin(half));
}

/// Unit rotation axis of R (angle near pi) from R + R^T = 2 cos I + 2 (1 - cos) a a^T, signed like
/// sin_axis (= sin(theta) a, the antisymmetric part). Column of the largest diagonal: a_i^2 >= 1/3.
Eigen::Vector3d AxisNearPi(const Eigen::Matrix3d& R, double cos_theta, const Eigen::Vector3d& sin_axis) {
  const Eigen::Matrix3d a_aT =
      (0.5 * (R + R.transpose()) - cos_theta * Eigen::Matrix3d::Identity()) / (1.0 - cos_theta);
  Eigen::Index i = 0;
  a_aT.diagonal().maxCoeff(&i);
  Eigen::Vector3d axis = (a_aT.col(i) / std::sqrt(a_aT(i, i))).normalized();
  if (axis.dot(sin_axis) < 0.0) axis = -axis;
  return axis;
}

}  // namespace

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d Omega;
  Omega << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),       //
      -v.y(), v.x(), 0.0;
  return Omega;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& Omega) {
  return 0.5 *
         Eigen::Vector3d(Omega(2, 1) - Omega(1, 2), Omega(0, 2) - Omega(2, 0), Omega(1, 0) - Omega(0, 1));
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& phi) {
  // Rodrigues: R = I + sin(theta)/theta Phi + (1 - cos(theta))/theta^2 Phi^2.
  const double theta = phi.norm();
  const Eigen::Matrix3d Phi = Hat(phi);
  return Eigen::Matrix3d::Identity() + SinOverAngle(theta) * Phi + OneMinusCosOverAngle2(theta) * Phi * Phi;
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) {
  // Angle from atan2(sin, cos) rather than acos(trace): acos loses all precision near 0 and pi.
  const Eigen::Vector3d sin_axis = Vee(R);
  const double cos_theta = 0.5 * (R.trace() - 1.0);
  const double sin_theta = sin_axis.norm();
  const double theta = std::atan2(sin_theta, cos_theta);
  if (cos_theta < kNearPiCos) return theta * AxisNearPi(R, cos_theta, sin_axis);
  if (theta < kSeriesAngle) {
    const double t2 = theta * theta;
    return (1.0 + t2 / 6.0 + 7.0 * t2 * t2 / 360.0) * sin_axis;  // theta / sin(theta)
  }
  return (theta / sin_theta) * sin_axis;
}

Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi) {
  // Jr = I - (1 - cos)/theta^2 Phi + (theta - sin)/theta^3 Phi^2.
  const double theta = phi.norm();
  const Eigen::Matrix3d Phi = Hat(phi);
  return Eigen::Matrix3d::Identity() - OneMinusCosOverAngle2(theta) * Phi +
         AngleMinusSinOverAngle3(theta) * Phi * Phi;
}

Eigen::Matrix3d RightJacobianInverseSO3(const Eigen::Vector3d& phi) {
  // Jr^-1 = I + Phi / 2 + (1/theta^2 - (1 + cos)/(2 theta sin)) Phi^2.
  const double theta = phi.norm();
  const Eigen::Matrix3d Phi = Hat(phi);
  return Eigen::Matrix3d::Identity() + 0.5 * Phi + JacobianInverseCoefficient(theta) * Phi * Phi;
}

Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& phi) {
  return RightJacobianSO3(-phi);
}

Eigen::Matrix3d LeftJacobianInverseSO3(const Eigen::Vector3d& phi) {
  return RightJacobianInverseSO3(-phi);
}

Eigen::Matrix3d BoxplusSO3(const Eigen::Matrix3d& R, const Eigen::Vector3d& dphi) {
  return R * ExpSO3(dphi);
}

Eigen::Vector3d BoxminusSO3(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2) {
  return LogSO3(R2.transpose() * R1);
}

Eigen::Quaterniond QuaternionFromRotation(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

Eigen::Matrix3d RotationFromQuaternion(const Eigen::Quaterniond& q) {
  PGFF_CHECK(q.squaredNorm() > 0.0, "RotationFromQuaternion: zero quaternion");
  return q.normalized().toRotationMatrix();
}

Eigen::Matrix3d RotationFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad) {
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  Eigen::Matrix3d R;  // Rz(yaw) * Ry(pitch) * Rx(roll), multiplied out.
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

Eigen::Vector3d RollPitchYawFromRotation(const Eigen::Matrix3d& R) {
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  // Locked: R = Rz(yaw) Ry(+-pi/2) Rx(roll) depends on roll -/+ yaw only; with roll = 0, R(0,1) = -sin(yaw)
  // and R(1,1) = cos(yaw).
  if (cos_pitch < kGimbalLockCosPitch) return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace pgff::lie

// SO(3) maths on plain Eigen types (double). Rotations are 3x3 matrices R_a_b mapping b-frame vectors to the
// a frame; tangent vectors phi are rotation vectors (axis * angle, rad), |phi| <= pi for Log's output.
//
// Jacobian conventions (Barfoot, "State Estimation for Robotics", 2017, ch. 7), for small d:
//   Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d)   (right Jacobian)
//   Exp(phi + d) ~= Exp(Jl(phi) d) Exp(phi)   (left Jacobian),   Jl(phi) = Jr(-phi) = Exp(phi) Jr(phi)
//   Log(Exp(phi) Exp(d)) ~= phi + Jr^-1(phi) d,   Log(Exp(d) Exp(phi)) ~= phi + Jl^-1(phi) d
// The inverses are singular at |phi| = 2 pi only; every function here is finite for |phi| < 2 pi.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pgff::lie {

/// Skew-symmetric matrix [v]x with Hat(a) * b = a x b.
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);
/// Inverse of Hat: the vector of a skew-symmetric matrix (only the antisymmetric part is read).
Eigen::Vector3d Vee(const Eigen::Matrix3d& Omega);

/// Exponential map: rotation of |phi| rad about phi / |phi| (Rodrigues; Taylor series near 0).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& phi);
/// Logarithm: rotation vector with angle in [0, pi]. Accurate near identity (relative) and near pi (axis
/// from the symmetric part); at exactly pi the sign of the axis is arbitrary (both are valid logs).
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);

/// Right Jacobian Jr(phi): Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d).
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi);
/// Inverse of the right Jacobian: Log(Exp(phi) Exp(d)) ~= phi + Jr^-1(phi) d.
Eigen::Matrix3d RightJacobianInverseSO3(const Eigen::Vector3d& phi);
/// Left Jacobian Jl(phi) = Jr(-phi): Exp(phi + d) ~= Exp(Jl(phi) d) Exp(phi).
Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& phi);
/// Inverse of the left Jacobian: Log(Exp(d) Exp(phi)) ~= phi + Jl^-1(phi) d.
Eigen::Matrix3d LeftJacobianInverseSO3(const Eigen::Vector3d& phi);

/// Right-perturbation boxplus: R ⊞ dphi = R * Exp(dphi) (dphi in the body frame of R, rad).
Eigen::Matrix3d BoxplusSO3(const Eigen::Matrix3d& R, const Eigen::Vector3d& dphi);
/// Boxminus matching BoxplusSO3: R1 ⊟ R2 = Log(R2^T R1), so R2 ⊞ (R1 ⊟ R2) = R1.
Eigen::Vector3d BoxminusSO3(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2);

/// Unit quaternion of a rotation matrix, canonical sign w >= 0 (Eigen stores x, y, z, w).
Eigen::Quaterniond QuaternionFromRotation(const Eigen::Matrix3d& R);
/// Rotation matrix of a quaternion; q is normalised first and must be non-zero.
Eigen::Matrix3d RotationFromQuaternion(const Eigen::Quaterniond& q);

/// Intrinsic ZYX (yaw-pitch-roll) Euler angles, rad: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d RotationFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad);
/// Inverse of RotationFromRollPitchYaw as [roll, pitch, yaw], rad: roll, yaw in [-pi, pi], pitch in
/// [-pi/2, pi/2]. At gimbal lock (|pitch| = pi/2) only roll -/+ yaw is defined; roll is set to 0 there.
Eigen::Vector3d RollPitchYawFromRotation(const Eigen::Matrix3d& R);

}  // namespace pgff::lie

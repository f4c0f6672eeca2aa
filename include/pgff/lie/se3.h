// SE(3) maths on plain Eigen types (double). Poses are Eigen::Isometry3d T_a_b (p_a = R p_b + t).
//
// Tangent layout: xi = [rho; phi], TRANSLATION FIRST (rho, m), ROTATION SECOND (phi, rad), as in Barfoot,
// "State Estimation for Robotics" (2017), ch. 7. Note that rho is not the translation of Exp(xi):
// Exp(xi) = [Exp(phi), Jl(phi) rho; 0, 1].
//
// Jacobian conventions, as for SO(3) (so3.h), for small d:
//   Exp(xi + d) ~= Exp(xi) Exp(Jr(xi) d),   Exp(xi + d) ~= Exp(Jl(xi) d) Exp(xi),   Jr(xi) = Jl(-xi).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pgff/lie/so3.h"

namespace pgff::lie {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Named HatSE3 / VeeSE3 rather than overloading Hat / Vee: overloads on Eigen types are ambiguous for
// expression arguments such as T.translation() or xi.head<3>().
/// Twist matrix [Hat(phi), rho; 0, 0] of xi = [rho; phi].
Eigen::Matrix4d HatSE3(const Vector6d& xi);
/// Inverse of HatSE3: [rho; phi] (the rotation block's antisymmetric part is read).
Vector6d VeeSE3(const Eigen::Matrix4d& Xi);

/// Exponential map of xi = [rho (m); phi (rad)].
Eigen::Isometry3d ExpSE3(const Vector6d& xi);
/// Logarithm [rho; phi] with |phi| <= pi; inherits LogSO3's accuracy near identity and pi.
Vector6d LogSE3(const Eigen::Isometry3d& T);

/// Adjoint [R, Hat(t) R; 0, R] for the [rho; phi] layout: Exp(Adjoint(T) xi) = T Exp(xi) T^-1.
Matrix6d Adjoint(const Eigen::Isometry3d& T);

/// Barfoot's Q(rho, phi), the top-right block of the SE(3) left Jacobian.
Eigen::Matrix3d LeftJacobianQSE3(const Vector6d& xi);
/// Left Jacobian [Jl(phi), Q; 0, Jl(phi)]: Exp(xi + d) ~= Exp(Jl(xi) d) Exp(xi).
Matrix6d LeftJacobianSE3(const Vector6d& xi);
/// Inverse of the left Jacobian, [Jl^-1, -Jl^-1 Q Jl^-1; 0, Jl^-1] (phi blocks).
Matrix6d LeftJacobianInverseSE3(const Vector6d& xi);
/// Right Jacobian Jr(xi) = Jl(-xi): Exp(xi + d) ~= Exp(xi) Exp(Jr(xi) d).
Matrix6d RightJacobianSE3(const Vector6d& xi);
/// Inverse of the right Jacobian, Jl^-1(-xi).
Matrix6d RightJacobianInverseSE3(const Vector6d& xi);

/// Right-perturbation boxplus T ⊕ delta = T * Exp(delta), delta = [rho; phi] in the body frame (eq 17).
Eigen::Isometry3d BoxplusSE3(const Eigen::Isometry3d& T, const Vector6d& delta);
/// Boxminus matching BoxplusSE3: T1 ⊖ T2 = Log(T2^-1 T1), so T2 ⊕ (T1 ⊖ T2) = T1.
Vector6d BoxminusSE3(const Eigen::Isometry3d& T1, const Eigen::Isometry3d& T2);

/// The pose of an extrinsic as configuration files give it: translation (m) and intrinsic ZYX roll, pitch,
/// yaw in degrees (RotationFromRollPitchYaw).
Eigen::Isometry3d PoseFromTranslationRollPitchYawDeg(const Eigen::Vector3d& t_m, const Eigen::Vector3d& rpy_deg);

}  // namespace pgff::lie

#include "pgff/lie/se3.h"

#include <cmath>

namespace pgff::lie {

namespace {

// Below this angle (rad) Q's coefficients use Taylor series through theta^6 (truncation < 1e-16 here);
// above it the closed forms lose at most ~eps / theta to cancellation.
constexpr double kQSeriesAngle = 0.1;

Eigen::Vector3d Rho(const Vector6d& xi) {
  return xi.head<3>();
}
Eigen::Vector3d Phi(const Vector6d& xi) {
  return xi.tail<3>();
}

Vector6d Stack(const Eigen::Vector3d& rho, const Eigen::Vector3d& phi) {
  Vector6d xi;
  xi << rho, phi;
  return xi;
}

Eigen::Isometry3d MakeIsometry(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

/// [A, B; 0, A], the block shape shared by the adjoint and the SE(3) Jacobians.
Matrix6d UpperBlockTriangular(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  Matrix6d M;
  M << A, B, Eigen::Matrix3d::Zero(), A;
  return M;
}

/// The three scalar coefficients of Barfoot's Q(rho, phi) as functions of theta = |phi|.
struct QCoefficients {
  double c1;  ///< (theta - sin) / theta^3
  double c2;  ///< (theta^2 + 2 cos - 2) / (2 theta^4)
  double c3;  ///< (2 theta - 3 sin + theta cos) / (2 theta^5)
};

QCoefficients ComputeQCoefficients(double theta) {
  const double t2 = theta * theta;
  if (theta < kQSeriesAngle) {
    const double t4 = t2 * t2, t6 = t4 * t2;
    return {1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0 - t6 / 362880.0,
            1.0 / 24.0 - t2 / 720.0 + t4 / 40320.0 - t6 / 3628800.0,
            1.0 / 120.0 - t2 / 2520.0 + t4 / 120960.0 - t6 / 9979200.0};
  }
  const double s = std::sin(theta), c = std::cos(theta);
  const double half_sin = std::sin(0.5 * theta);
  return {(theta - s) / (t2 * theta),
          (t2 - 4.0 * half_sin * half_sin) / (2.0 * t2 * t2),  // 2 cos - 2 = -4 sin^2(theta/2)
          (2.0 * theta - 3.0 * s + theta * c) / (2.0 * t2 * t2 * theta)};
}

}  // namespace

Eigen::Matrix4d HatSE3(const Vector6d& xi) {
  Eigen::Matrix4d Xi = Eigen::Matrix4d::Zero();
  Xi.topLeftCorner<3, 3>() = Hat(Phi(xi));
  Xi.topRightCorner<3, 1>() = Rho(xi);
  return Xi;
}

Vector6d VeeSE3(const Eigen::Matrix4d& Xi) {
  return Stack(Xi.topRightCorner<3, 1>(), Vee(Xi.topLeftCorner<3, 3>()));
}

Eigen::Isometry3d ExpSE3(const Vector6d& xi) {
  return MakeIsometry(ExpSO3(Phi(xi)), LeftJacobianSO3(Phi(xi)) * Rho(xi));
}

Vector6d LogSE3(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d phi = LogSO3(T.linear());
  return Stack(LeftJacobianInverseSO3(phi) * T.translation(), phi);
}

Matrix6d Adjoint(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return UpperBlockTriangular(R, Hat(T.translation()) * R);
}

Eigen::Matrix3d LeftJacobianQSE3(const Vector6d& xi) {
  // Q = 1/2 P + c1 (FP + PF + FPF) + c2 (FFP + PFF - 3 FPF) + c3 (FPFF + FFPF), P = rho^, F = phi^.
  const Eigen::Matrix3d P = Hat(Rho(xi));
  const Eigen::Matrix3d F = Hat(Phi(xi));
  const QCoefficients k = ComputeQCoefficients(Phi(xi).norm());
  const Eigen::Matrix3d FP = F * P, PF = P * F, FPF = FP * F;
  return 0.5 * P + k.c1 * (FP + PF + FPF) + k.c2 * (F * FP + PF * F - 3.0 * FPF) + k.c3 * (FPF * F + F * FPF);
}

Matrix6d LeftJacobianSE3(const Vector6d& xi) {
  return UpperBlockTriangular(LeftJacobianSO3(Phi(xi)), LeftJacobianQSE3(xi));
}

Matrix6d LeftJacobianInverseSE3(const Vector6d& xi) {
  const Eigen::Matrix3d Jl_inv = LeftJacobianInverseSO3(Phi(xi));
  return UpperBlockTriangular(Jl_inv, -Jl_inv * LeftJacobianQSE3(xi) * Jl_inv);
}

Matrix6d RightJacobianSE3(const Vector6d& xi) {
  return LeftJacobianSE3(-xi);
}

Matrix6d RightJacobianInverseSE3(const Vector6d& xi) {
  return LeftJacobianInverseSE3(-xi);
}

Eigen::Isometry3d BoxplusSE3(const Eigen::Isometry3d& T, const Vector6d& delta) {
  return T * ExpSE3(delta);
}

Vector6d BoxminusSE3(const Eigen::Isometry3d& T1, const Eigen::Isometry3d& T2) {
  return LogSE3(T2.inverse(Eigen::Isometry) * T1);
}

Eigen::Isometry3d PoseFromTranslationRollPitchYawDeg(const Eigen::Vector3d& t_m, const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d rpy_rad = rpy_deg * M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RotationFromRollPitchYaw(rpy_rad.x(), rpy_rad.y(), rpy_rad.z());
  T.translation() = t_m;
  return T;
}

}  // namespace pgff::lie

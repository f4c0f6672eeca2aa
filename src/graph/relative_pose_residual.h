// The templated edge residual for Ceres autodiff (private to the graph module):
//   r = L^T Log(T_i_j^-1 T_i^-1 T_j),  Log = [Jl(phi)^-1 t; phi]  (Barfoot 2017, eq 7.86 / lie/se3.h).
// Parameter blocks: q_i (Eigen order x y z w), t_i, q_j, t_j.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "pgff/lie/se3.h"

namespace pgff::graph_internal {

/// phi = Log(q) for a unit quaternion, as ceres::QuaternionToAngleAxis but in Eigen's storage order. At
/// exactly zero rotation the limit 2 v is used so that Jets never take sqrt(0).
template <typename T>
Eigen::Matrix<T, 3, 1> QuaternionLog(const Eigen::Quaternion<T>& q_in) {
  using std::atan2;
  using std::sqrt;
  // q and -q are the same rotation: take w >= 0 so that |phi| <= pi.
  const Eigen::Quaternion<T> q = q_in.w() < T(0) ? Eigen::Quaternion<T>(-q_in.coeffs()) : q_in;
  const Eigen::Matrix<T, 3, 1> v = q.vec();
  const T sin_sq = v.squaredNorm();
  if (sin_sq > T(0)) {
    const T sin_half = sqrt(sin_sq);
    return (T(2) * atan2(sin_half, q.w()) / sin_half) * v;
  }
  return T(2) * v;
}

template <typename T>
Eigen::Matrix<T, 3, 3> Skew(const Eigen::Matrix<T, 3, 1>& w) {
  Eigen::Matrix<T, 3, 3> W;
  W << T(0), -w.z(), w.y(), w.z(), T(0), -w.x(), -w.y(), w.x(), T(0);
  return W;
}

/// Jl(phi)^-1 = I - 1/2 Phi + c Phi^2, c = 1/theta^2 - cot(theta/2) / (2 theta). The cot form stays finite
/// at theta = pi; below theta^2 = 1e-6 the Taylor series c = 1/12 + theta^2/720 is used (error ~theta^4).
template <typename T>
Eigen::Matrix<T, 3, 3> LeftJacobianInverseSO3(const Eigen::Matrix<T, 3, 1>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = phi.squaredNorm();
  T c;
  if (theta_sq < T(1e-6)) {
    c = T(1.0 / 12.0) + theta_sq / T(720.0);
  } else {
    const T theta = sqrt(theta_sq);
    const T half = theta / T(2);
    c = T(1) / theta_sq - cos(half) / (T(2) * theta * sin(half));
  }
  const Eigen::Matrix<T, 3, 3> Phi = Skew(phi);
  return Eigen::Matrix<T, 3, 3>::Identity() - T(0.5) * Phi + c * Phi * Phi;
}

struct RelativePoseResidual {
  RelativePoseResidual(const Eigen::Isometry3d& T_i_j, const lie::Matrix6d& sqrt_info)
      : q_j_i_measured(Eigen::Quaterniond(T_i_j.rotation()).conjugate()),
        t_i_j_measured(T_i_j.translation()),
        sqrt_information(sqrt_info) {}

  template <typename T>
  bool operator()(const T* q_i_ptr, const T* t_i_ptr, const T* q_j_ptr, const T* t_j_ptr, T* r_ptr) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_i(q_i_ptr), q_j(q_j_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_i(t_i_ptr), t_j(t_j_ptr);
    // T_i^-1 T_j = (q_i^-1 q_j, q_i^-1 (t_j - t_i)).
    const Eigen::Quaternion<T> q_i_inv = q_i.conjugate();
    const Eigen::Quaternion<T> q_ij = q_i_inv * q_j;
    const Eigen::Matrix<T, 3, 1> t_ij = q_i_inv * (t_j - t_i);
    // E = T_i_j_measured^-1 (T_i^-1 T_j).
    const Eigen::Quaternion<T> q_meas_inv = q_j_i_measured.cast<T>();
    const Eigen::Quaternion<T> q_e = q_meas_inv * q_ij;
    const Eigen::Matrix<T, 3, 1> t_e = q_meas_inv * (t_ij - t_i_j_measured.cast<T>());
    const Eigen::Matrix<T, 3, 1> phi = QuaternionLog(q_e);
    Eigen::Matrix<T, 6, 1> xi;
    xi.template head<3>() = LeftJacobianInverseSO3(phi) * t_e;
    xi.template tail<3>() = phi;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(r_ptr);
    r = sqrt_information.cast<T>() * xi;
    return true;
  }

  Eigen::Quaterniond q_j_i_measured;  ///< rotation of T_i_j^-1
  Eigen::Vector3d t_i_j_measured;
  lie::Matrix6d sqrt_information;
};

}  // namespace pgff::graph_internal

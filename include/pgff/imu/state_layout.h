// The 15-dim error state of the filter (paper eq (1): x = [R p v b_g b_a]) as a named table, and the
// boxplus / boxminus that tie it to NavState. The IEKF, the propagation and the covariances all use it.
//
//   block   rows    perturbation (hat = estimate)                 frame / unit
//   kRot    0..2    R_world_imu = R_hat * Exp(dtheta)              body (IMU) frame, rad (right perturbation)
//   kPos    3..5    p_world_imu = p_hat + dp                       world, m
//   kVel    6..8    v_world_imu = v_hat + dv                       world, m/s
//   kBg     9..11   gyro_bias   = bg_hat + dbg                     IMU, rad/s
//   kBa     12..14  accel_bias  = ba_hat + dba                     IMU, m/s^2
//
// Gravity is not part of the state (fixed in NavState at initialisation, world z up).
#pragma once

#include <Eigen/Core>

#include "pgff/common/nav_state.h"

namespace pgff {

namespace state {
inline constexpr int kRot = 0, kPos = 3, kVel = 6, kBg = 9, kBa = 12, kDim = 15;
using Cov = Eigen::Matrix<double, kDim, kDim>;
using Vec = Eigen::Matrix<double, kDim, 1>;
}  // namespace state

/// x ⊞ delta with the table above. Stamp and gravity are copied from x.
NavState Boxplus(const NavState& x, const state::Vec& delta);

/// a ⊟ b: the delta with b ⊞ delta = a (rotation part Log(R_b^T R_a), |.| <= pi).
state::Vec Boxminus(const NavState& a, const NavState& b);

}  // namespace pgff

// One step of the IMU process model and its error-state Jacobians (the discrete model behind
// ImuPropagator; FAST-LIO2's `get_f`, `df_dx`, `df_dw` with esekfom's predict).
//
// Input over a step of dt seconds: measured gyro w_m and accel a_m (in FAST-LIO2 the mid-point of two
// consecutive samples). With w = w_m - bg, a = a_m - ba, phi = w dt and Gamma = Exp(phi / 2):
//   R' = R Exp(phi)
//   v' = v + a_w dt,              a_w = R Gamma a + g        (world acceleration of the step)
//   p' = p + v dt + 1/2 a_w dt^2
//   bg' = bg + n_bg dt,  ba' = ba + n_ba dt                   (random walks)
// R Gamma is the attitude at the middle of the step. FAST-LIO2 uses R (the attitude at the start), whose
// error in a_w is first order in w dt (a tilt of g by |w| dt / 2 per step); the mid attitude makes the step
// second order at the cost of one more Exp. Constant rotation rate and constant world acceleration are
// integrated exactly either way.
//
// Error-state Jacobians (layout state_layout.h; right perturbation of R), Jr = RightJacobianSO3,
// J = Jr(phi / 2), A = R Gamma [a]x J / 2 (how a bias on w tilts a_w), B = R Gamma:
//
//   F (x' wrt x)  | dtheta          dp    dv      dbg                 dba
//   dtheta'       | Exp(-phi)       0     0       -Jr(phi) dt         0
//   dp'           | -R[Gamma a]x dt^2/2  I  I dt  A dt^3 / 2          -B dt^2 / 2
//   dv'           | -R[Gamma a]x dt  0    I       A dt^2              -B dt
//   dbg'          | 0               0     0       I                   0
//   dba'          | 0               0     0       0                   I
//
//   G (x' wrt the noise n = [n_g n_a n_bg n_ba], divided by dt), with w_true = w_m - bg - n_g, etc.:
//                 | n_g             n_a          n_bg   n_ba
//   dtheta'       | -Jr(phi)        0            0      0
//   dp'           | A dt^2 / 2      -B dt / 2    0      0
//   dv'           | A dt            -B           0      0
//   dbg'          | 0               0            I      0
//   dba'          | 0               0            0      I
//
// Covariance: P' = F P F^T + G Qc G^T dt, Qc = diag(sg^2 I, sa^2 I, sbg^2 I, sba^2 I) from the continuous
// densities of ImuParams (white noise of density s held over dt has variance s^2 / dt, hence the dt).
#pragma once

#include <Eigen/Core>

#include "pgff/common/nav_state.h"
#include "pgff/imu/params.h"
#include "pgff/imu/state_layout.h"

namespace pgff {

namespace noise {
/// Layout of the IMU noise vector n (columns of G).
inline constexpr int kGyro = 0, kAccel = 3, kGyroBias = 6, kAccelBias = 9, kDim = 12;
using Cov = Eigen::Matrix<double, kDim, kDim>;
}  // namespace noise

/// Raw (not bias-corrected) input held over one step, IMU frame.
struct ImuInput {
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
};

struct StepJacobians {
  state::Cov F;
  Eigen::Matrix<double, state::kDim, noise::kDim> G;
};

/// The mean of one step; stamp_ns is left unchanged (the caller sets it).
NavState PredictMean(const NavState& x, const ImuInput& u, double dt_s);

/// World acceleration a_w = R Gamma (a_m - ba) + g used by the step (m/s^2).
Eigen::Vector3d StepWorldAcceleration(const NavState& x, const ImuInput& u, double dt_s);

/// F and G of the table above, at the estimate x before the step.
StepJacobians ComputeStepJacobians(const NavState& x, const ImuInput& u, double dt_s);

/// Qc: continuous-time noise densities squared, in the noise layout.
noise::Cov ContinuousNoiseCovariance(const ImuParams& params);

/// x <- f(x, u, dt), P <- F P F^T + G Qc G^T dt (P kept symmetric).
void PropagateStep(NavState& x, state::Cov& P, const ImuInput& u, double dt_s, const noise::Cov& Qc);

}  // namespace pgff

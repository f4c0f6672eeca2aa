#include "pgff/eval/drift_covariance.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "pgff/common/error.h"
#include "pgff/common/rng.h"
#include "pgff/lie/so3.h"

namespace pgff::eval {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

Trajectory StraightLine(int poses, double step_m) {
  Trajectory t;
  for (int k = 0; k < poses; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(step_m * k, 0.0, 0.0);
    t.Add(1000 * k, T);
  }
  return t;
}

// A curve that turns and climbs, so the lever-arm terms and the body-to-world turns all matter.
Trajectory Curve(int poses) {
  Trajectory t;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d step = [] {
    Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
    d.linear() = lie::ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.08));
    d.translation() = Eigen::Vector3d(0.8, 0.1, 0.05);
    return d;
  }();
  for (int k = 0; k < poses; ++k) {
    t.Add(1000 * k, T);
    T = T * step;
  }
  return t;
}

// est = ref with every increment perturbed as the model says: rotation Exp(n_theta) on the right, the
// translation of the increment shifted by n_p (body), both N(0, q ds I).
Trajectory Perturbed(const Trajectory& ref, double q_rot, double q_pos, Rng& rng) {
  Trajectory est;
  Eigen::Isometry3d T = ref.poses[0];
  est.Add(ref.stamps_ns[0], T);
  for (std::size_t k = 1; k < ref.Size(); ++k) {
    Eigen::Isometry3d dT = ref.poses[k - 1].inverse(Eigen::Isometry) * ref.poses[k];
    const double ds = dT.translation().norm();
    dT.linear() = dT.linear() * lie::ExpSO3(std::sqrt(q_rot * ds) *
                                            Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian()));
    dT.translation() +=
        std::sqrt(q_pos * ds) * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    T = T * dT;
    est.Add(ref.stamps_ns[k], T);
  }
  return est;
}

TEST(DriftBasis, StraightLineHasTheClosedForm) {
  // Unit steps along x: the position walk gives var = k per axis; a heading walk theta_j = sum of j unit
  // steps moves y_k = sum_{j<k} theta_z,j, so var(y_k) = sum_{m=1}^{k-1} m^2 = (k-1) k (2k-1) / 6.
  const DriftBasis b = AccumulateDriftBasis(StraightLine(11, 1.0), PoseCovariance6::Zero());
  ASSERT_EQ(b.rotation.size(), 11u);
  EXPECT_TRUE(b.rotation[0].isZero(0.0));
  EXPECT_TRUE(b.position[0].isZero(0.0));
  const int k = 10;
  EXPECT_NEAR(b.position[k](3, 3), k, 1e-12);
  EXPECT_NEAR(b.position[k](5, 5), k, 1e-12);
  EXPECT_NEAR((b.position[k].block<3, 3>(0, 0).norm()), 0.0, 1e-12);
  EXPECT_NEAR(b.rotation[k](2, 2), k, 1e-12);
  EXPECT_NEAR(b.rotation[k](4, 4), (k - 1) * k * (2 * k - 1) / 6.0, 1e-9);  // y from yaw
  EXPECT_NEAR(b.rotation[k](5, 5), (k - 1) * k * (2 * k - 1) / 6.0, 1e-9);  // z from pitch
  EXPECT_NEAR(b.rotation[k](3, 3), 0.0, 1e-12);                             // x: no lever arm along the path
}

TEST(DriftBasis, WorldCovariancesAddTheScaledDrift) {
  const Trajectory t = StraightLine(5, 2.0);
  const DriftBasis b = AccumulateDriftBasis(t, PoseCovariance6::Zero());
  std::vector<PoseCovariance6> filter(5, 1e-6 * PoseCovariance6::Identity());
  DriftModelParams rates;
  rates.rot_sigma_deg_per_sqrt_m = 0.5;
  rates.pos_sigma_m_per_sqrt_m = 0.01;
  const std::vector<PoseCovariance6> w = WorldCovariances(filter, b, rates);
  const double q_rot = std::pow(0.5 * kDegToRad, 2), q_pos = 1e-4;
  EXPECT_NEAR(w[4](3, 3), 1e-6 + q_pos * 8.0, 1e-15);
  EXPECT_NEAR(w[4](2, 2), 1e-6 + q_rot * 8.0, 1e-15);
  EXPECT_NEAR(w[0](0, 0), 1e-6, 0.0);
}

TEST(DriftBasis, MonteCarloErrorsHaveTheModelledCovariance) {
  // Trajectories drifting exactly as the model says: their anchored NEES against P + D must be 6 (the mean
  // of a chi-square with 6 degrees of freedom) at every pose; a wrong sign or frame in F would not be.
  const Trajectory ref = Curve(60);
  const double q_rot = std::pow(0.2 * kDegToRad, 2), q_pos = std::pow(0.003, 2);
  DriftModelParams rates;
  rates.rot_sigma_deg_per_sqrt_m = 0.2;
  rates.pos_sigma_m_per_sqrt_m = 0.003;
  Rng rng(7);
  constexpr int kRuns = 1500;
  const std::vector<PoseCovariance6> filter(ref.Size(), 1e-12 * PoseCovariance6::Identity());
  double nees_last = 0.0, nees_mid = 0.0;
  for (int r = 0; r < kRuns; ++r) {
    const Trajectory est = Perturbed(ref, q_rot, q_pos, rng);
    const std::vector<PoseCovariance6> world = WorldCovariances(est, filter, rates);
    const AnchoredPoseErrors a = ComputeAnchoredPoseErrors(ref, est);
    for (std::size_t k : {std::size_t{30}, ref.Size() - 1}) {
      const PoseCovariance6 S = AnchorCovariance(world[k], a.R_align);
      const double nees = a.errors[k].dot(S.ldlt().solve(a.errors[k]));
      (k == 30 ? nees_mid : nees_last) += nees / kRuns;
    }
  }
  // Standard error of the mean: sqrt(12 / 1500) = 0.09; the anchor's yaw removal takes up to 1 dof.
  EXPECT_NEAR(nees_mid, 6.0, 0.6);
  EXPECT_NEAR(nees_last, 6.0, 0.6);
}

TEST(DriftBasis, TheFirstPosesTiltIsCarriedRigidly) {
  // est = E ref with E a tilt (and a yaw, which the anchor removes) about the start: the errors are a
  // rank-2 Gaussian, so their NEES against P + C (C from the first pose's covariance, no random walk) is a
  // chi-square with 2 degrees of freedom, mean 2, at every pose however far from the start.
  const Trajectory ref = Curve(50);
  constexpr double kTiltSigmaRad = 0.005, kYawSigmaRad = 0.05;
  // A floor well under the tilt's effect (0.005 rad, 0.2 m at 40 m) but over its second-order terms.
  PoseCovariance6 floor = PoseCovariance6::Zero();
  floor.diagonal() << Eigen::Vector3d::Constant(1e-8), Eigen::Vector3d::Constant(1e-4);
  PoseCovariance6 P_first = floor;
  // Rotation block in the body frame of pose 0, which is the world frame here (ref starts at identity).
  P_first.diagonal().head<3>() << kTiltSigmaRad * kTiltSigmaRad, kTiltSigmaRad * kTiltSigmaRad,
      kYawSigmaRad * kYawSigmaRad;
  std::vector<PoseCovariance6> filter(ref.Size(), floor);
  filter[0] = P_first;
  DriftModelParams no_walk;
  no_walk.rot_sigma_deg_per_sqrt_m = no_walk.pos_sigma_m_per_sqrt_m = 0.0;
  Rng rng(3);
  constexpr int kRuns = 2000;
  double nees_last = 0.0;
  for (int r = 0; r < kRuns; ++r) {
    Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
    E.linear() =
        Eigen::AngleAxisd(kYawSigmaRad * rng.Gaussian(), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        lie::ExpSO3(Eigen::Vector3d(kTiltSigmaRad * rng.Gaussian(), kTiltSigmaRad * rng.Gaussian(), 0.0));
    Trajectory est;
    for (std::size_t k = 0; k < ref.Size(); ++k) est.Add(ref.stamps_ns[k], E * ref.poses[k]);
    const std::vector<PoseCovariance6> world = WorldCovariances(est, filter, no_walk);
    const AnchoredPoseErrors a = ComputeAnchoredPoseErrors(ref, est);
    const PoseCovariance6 S = AnchorCovariance(world.back(), a.R_align);
    nees_last += a.errors.back().dot(S.ldlt().solve(a.errors.back())) / kRuns;
  }
  EXPECT_NEAR(nees_last, 2.0, 0.3);  // standard error sqrt(4 / 2000) = 0.045; the floor adds < 0.1
  // Without C the same errors are hopelessly overconfident.
  Trajectory est;
  Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  E.linear() = lie::ExpSO3(Eigen::Vector3d(kTiltSigmaRad, 0.0, 0.0));
  for (std::size_t k = 0; k < ref.Size(); ++k) est.Add(ref.stamps_ns[k], E * ref.poses[k]);
  const std::vector<PoseCovariance6> tiny(ref.Size(), floor);
  EXPECT_GT(ComputeAnchoredPoseNees(ref, est, WorldCovariances(est, tiny, no_walk)).mean, 1e3);
}

TEST(DriftFit, RecoversTheRatesThatMadeTheErrors) {
  const Trajectory ref = Curve(80);
  const double sigma_rot_deg = 0.05, sigma_pos_m = 0.002;
  Rng rng(11);
  std::vector<DriftFitRun> runs;
  for (int r = 0; r < 30; ++r) {
    DriftFitRun run;
    run.ref = ref;
    run.est = Perturbed(ref, std::pow(sigma_rot_deg * kDegToRad, 2), sigma_pos_m * sigma_pos_m, rng);
    run.filter.assign(ref.Size(), 1e-12 * PoseCovariance6::Identity());
    runs.push_back(run);
  }
  const DriftFit fit = FitDriftModel(runs);
  EXPECT_NEAR(fit.rates.rot_sigma_deg_per_sqrt_m / sigma_rot_deg, 1.0, 0.25);
  EXPECT_NEAR(fit.rates.pos_sigma_m_per_sqrt_m / sigma_pos_m, 1.0, 0.25);
  ASSERT_EQ(fit.nees_mean.size(), 30u);
  EXPECT_EQ(fit.poses, 30u * 79u);
  double mean = 0.0;
  for (double n : fit.nees_mean) mean += n / 30.0;
  EXPECT_GT(mean, 3.0);
  EXPECT_LT(mean, 9.0);
  EXPECT_THROW(FitDriftModel({}), InputError);
}

TEST(DriftModelParams, NegativeRatesAreRejected) {
  DriftModelParams p;
  EXPECT_TRUE(p.Validate().empty());
  p.rot_sigma_deg_per_sqrt_m = -1.0;
  ASSERT_EQ(p.Validate().size(), 1u);
  EXPECT_NE(p.Validate()[0].find("rot_sigma_deg_per_sqrt_m"), std::string::npos);
}

}  // namespace
}  // namespace pgff::eval

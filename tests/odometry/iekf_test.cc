#include "pgff/odometry/iekf.h"

#include <gtest/gtest.h>

#include "pgff/common/rng.h"
#include "pgff/lie/so3.h"

namespace pgff {
namespace {

// Points on the six faces of a 12 x 8 x 4 m room centred at the origin (all 6 DoF observable).
std::vector<Eigen::Vector3d> RoomPoints(Rng& rng, int per_face) {
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d half(6, 4, 2);
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      for (int i = 0; i < per_face; ++i) {
        Eigen::Vector3d p(rng.Uniform(-half.x(), half.x()), rng.Uniform(-half.y(), half.y()),
                          rng.Uniform(-half.z(), half.z()));
        p[axis] = side * half[axis];
        pts.push_back(p);
      }
    }
  }
  return pts;
}

struct Scene {
  LocalMap map{LocalMapParams{}};
  NavState truth;
  std::vector<Eigen::Vector3d> points_imu;
};

Scene MakeScene() {
  Rng rng(5);
  Scene s;
  LocalMapParams map_params;
  map_params.voxel_size_m = 0.5;
  s.map = LocalMap(map_params);
  s.map.Insert(RoomPoints(rng, 6000));
  s.truth.R_world_imu = lie::RotationFromRollPitchYaw(0.02, -0.01, 0.3);
  s.truth.p_world_imu = Eigen::Vector3d(0.5, -0.3, 0.2);
  for (const Eigen::Vector3d& p_world : RoomPoints(rng, 400)) {
    s.points_imu.push_back(s.truth.R_world_imu.transpose() * (p_world - s.truth.p_world_imu));
  }
  return s;
}

state::Cov PriorCovariance() {
  state::Cov P = state::Cov::Identity() * 1e-4;
  P.block<3, 3>(state::kRot, state::kRot) *= 10.0;  // 1.8 deg std
  P.block<3, 3>(state::kPos, state::kPos) *= 100.0;  // 0.1 m std
  return P;
}

TEST(IekfTest, RecoversAKnownOffsetOnAPlanarSceneInFewIterations) {
  const Scene s = MakeScene();
  NavState prior = s.truth;
  prior.R_world_imu = s.truth.R_world_imu * lie::ExpSO3(Eigen::Vector3d(0.01, -0.015, 0.02));
  prior.p_world_imu += Eigen::Vector3d(0.12, -0.08, 0.05);
  const IteratedEkf iekf(IekfParams{}, GncParams{}, false);
  const IekfResult r = iekf.Update(prior, PriorCovariance(), s.points_imu, {}, s.map);
  EXPECT_LT((r.state.p_world_imu - s.truth.p_world_imu).norm(), 2e-3);
  // The iterations stop once every component moves less than convergence_eps = 1e-3: the remaining
  // rotation error is below that step.
  EXPECT_LT(lie::LogSO3(s.truth.R_world_imu.transpose() * r.state.R_world_imu).norm(), 5e-4);
  EXPECT_LE(r.iterations, 4);
  EXPECT_GT(r.num_correspondences, 2000);
  EXPECT_TRUE(std::isfinite(r.condition_number));
  // The posterior is tighter than the prior in the observed pose block.
  EXPECT_LT(r.covariance(state::kPos, state::kPos), PriorCovariance()(state::kPos, state::kPos) / 10);
}

TEST(IekfTest, ZeroWeightsRemoveAPointsInfluence) {
  const Scene s = MakeScene();
  NavState prior = s.truth;
  prior.p_world_imu += Eigen::Vector3d(0.05, 0.02, -0.03);
  std::vector<Eigen::Vector3d> with_outliers = s.points_imu;
  std::vector<double> weights(s.points_imu.size(), 1.0);
  for (std::size_t i = 0; i < 200; ++i) {  // shifted 8 cm off their planes: within the gate, wrong
    with_outliers.push_back(s.points_imu[i] + Eigen::Vector3d(0.08, 0.08, 0.08));
    weights.push_back(0.0);
  }
  const IteratedEkf iekf(IekfParams{}, GncParams{}, false);
  const IekfResult clean = iekf.Update(prior, PriorCovariance(), s.points_imu, {}, s.map);
  const IekfResult masked = iekf.Update(prior, PriorCovariance(), with_outliers, weights, s.map);
  const IekfResult polluted = iekf.Update(prior, PriorCovariance(), with_outliers, {}, s.map);
  EXPECT_LT((clean.state.p_world_imu - masked.state.p_world_imu).norm(), 1e-12);
  EXPECT_GT((clean.state.p_world_imu - polluted.state.p_world_imu).norm(), 1e-3);
}

TEST(IekfTest, GncDownweightsOutliers) {
  const Scene s = MakeScene();
  NavState prior = s.truth;
  prior.p_world_imu += Eigen::Vector3d(0.05, 0.02, -0.03);
  std::vector<Eigen::Vector3d> with_outliers = s.points_imu;
  for (std::size_t i = 0; i < 300; ++i) with_outliers.push_back(s.points_imu[i] + Eigen::Vector3d(0.15, 0.15, 0.15));
  IekfParams params;
  params.max_residual_range_factor = 3.0;  // a loose gate so outliers reach the update
  GncParams gnc;
  gnc.noise_bound_m = 0.05;
  const IekfResult plain = IteratedEkf(params, gnc, false).Update(prior, PriorCovariance(), with_outliers, {}, s.map);
  const IekfResult robust = IteratedEkf(params, gnc, true).Update(prior, PriorCovariance(), with_outliers, {}, s.map);
  const double plain_error = (plain.state.p_world_imu - s.truth.p_world_imu).norm();
  const double robust_error = (robust.state.p_world_imu - s.truth.p_world_imu).norm();
  EXPECT_LT(robust_error, 0.5 * plain_error);
  EXPECT_LT(robust_error, 5e-3);
}

TEST(IekfTest, TooFewCorrespondencesKeepThePrior) {
  const Scene s = MakeScene();
  const std::vector<Eigen::Vector3d> few(s.points_imu.begin(), s.points_imu.begin() + 5);
  const IekfResult r = IteratedEkf(IekfParams{}, GncParams{}, false).Update(s.truth, PriorCovariance(), few, {}, s.map);
  EXPECT_TRUE(r.degenerate);
  EXPECT_EQ(r.state.p_world_imu, s.truth.p_world_imu);
}

TEST(GncTest, TlsAndGemanMcClureWeightsFollowYangEtAl) {
  EXPECT_DOUBLE_EQ(GncReweighting::TlsWeight(0.01, 0.1, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(GncReweighting::TlsWeight(1.0, 0.1, 1.0), 0.0);
  const double mid = GncReweighting::TlsWeight(0.1, 0.1, 1.0);  // r^2 = c^2 between mu/(mu+1) and (mu+1)/mu
  EXPECT_NEAR(mid, std::sqrt(2.0) - 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(GncReweighting::GemanMcClureWeight(0.0, 0.1, 1.0), 1.0);
  EXPECT_NEAR(GncReweighting::GemanMcClureWeight(0.1, 0.1, 1.0), 0.25, 1e-12);
}

}  // namespace
}  // namespace pgff

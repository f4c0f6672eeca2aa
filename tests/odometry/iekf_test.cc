#include "pgff/odometry/iekf.h"

#include <gtest/gtest.h>

#include "pgff/common/rng.h"
#include "pgff/lie/so3.h"
#include "pgff/odometry/gnc.h"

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

// A 40 m corridor along x (walls y = +-2, floor and ceiling z = +-1.5) closed by one end wall at x = 20:
// the end wall's few points alone hold the position along the axis.
std::vector<Eigen::Vector3d> CorridorPoints(Rng& rng, int per_surface, int on_end_wall) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < per_surface; ++i) {
    const double x = rng.Uniform(-20.0, 20.0);
    pts.emplace_back(x, -2.0, rng.Uniform(-1.5, 1.5));
    pts.emplace_back(x, 2.0, rng.Uniform(-1.5, 1.5));
    pts.emplace_back(x, rng.Uniform(-2.0, 2.0), -1.5);
    pts.emplace_back(x, rng.Uniform(-2.0, 2.0), 1.5);
  }
  for (int i = 0; i < on_end_wall; ++i)
    pts.emplace_back(20.0, rng.Uniform(-2.0, 2.0), rng.Uniform(-1.5, 1.5));
  return pts;
}

// GNC cuts the end wall's points when the prior is off along the axis by more than the noise bound (they
// carry the largest residuals); the information guard puts them back, and only along the axis.
TEST(IekfTest, GncGuardKeepsTheFewPointsThatHoldACorridorsAxis) {
  Rng rng(11);
  LocalMapParams map_params;
  map_params.voxel_size_m = 0.5;
  LocalMap map(map_params);
  map.Insert(CorridorPoints(rng, 8000, 3000));
  NavState truth;
  truth.p_world_imu = Eigen::Vector3d(2.0, 0.1, 0.0);
  std::vector<Eigen::Vector3d> points_imu;
  for (const Eigen::Vector3d& p : CorridorPoints(rng, 600, 80)) points_imu.push_back(p - truth.p_world_imu);
  NavState prior = truth;
  // Off along the axis by three noise bounds, far more than the prior's 0.1 m std admits: odometry that
  // slid along a corridor is confident where it is wrong.
  prior.p_world_imu.x() += 0.4;
  state::Cov P = PriorCovariance();
  P.block<3, 3>(state::kPos, state::kPos) /= 100.0;  // 1 cm std
  GncParams literal;  // Yang et al.'s GNC: one bound, no guard
  literal.guard_min_retained = 0.0;
  literal.noise_bound_per_range = 0.0;
  GncParams guarded = literal;
  guarded.guard_min_retained = GncParams{}.guard_min_retained;  // the default guard alone
  const IekfResult plain = IteratedEkf(IekfParams{}, literal, false).Update(prior, P, points_imu, {}, map);
  const IekfResult cut = IteratedEkf(IekfParams{}, literal, true).Update(prior, P, points_imu, {}, map);
  const IekfResult kept = IteratedEkf(IekfParams{}, guarded, true).Update(prior, P, points_imu, {}, map);
  const auto axis_error = [&](const IekfResult& r) {
    return std::abs(r.state.p_world_imu.x() - truth.p_world_imu.x());
  };
  // The plain update moves 90 % of the way (80 end-wall points against a 1 cm prior); literal GNC cuts
  // those points in the first iterations and stays near the prior; with the guard it follows the plain.
  EXPECT_LT(axis_error(plain), 0.05);
  EXPECT_GT(axis_error(cut), 0.3);
  EXPECT_LT(std::abs(kept.state.p_world_imu.x() - plain.state.p_world_imu.x()), 2e-3);
  EXPECT_EQ(cut.gnc_guarded_directions, 0);
  EXPECT_GE(kept.gnc_guarded_directions, 1);
  EXPECT_LT(kept.gnc_guarded_directions, 6);
  // Across the corridor both GNC variants agree with the plain update.
  EXPECT_LT((kept.state.p_world_imu - plain.state.p_world_imu).tail<2>().norm(), 2e-3);
  EXPECT_LT((cut.state.p_world_imu - plain.state.p_world_imu).tail<2>().norm(), 2e-3);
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

// Rows of a Jacobian: 200 that see every direction but x (index 3), and 20 that see only x.
struct GuardRows {
  Eigen::Matrix<double, 6, 6> H_0, H_g;
  Eigen::Matrix<double, 6, 1> z_0, z_g;
};

GuardRows MakeGuardRows(double x_row_weight) {
  Rng rng(3);
  GuardRows g{Eigen::Matrix<double, 6, 6>::Zero(), Eigen::Matrix<double, 6, 6>::Zero(),
              Eigen::Matrix<double, 6, 1>::Zero(), Eigen::Matrix<double, 6, 1>::Zero()};
  for (int k = 0; k < 220; ++k) {
    Eigen::Matrix<double, 6, 1> h;
    for (int j = 0; j < 6; ++j) h[j] = rng.Uniform(-1.0, 1.0);
    const bool x_row = k >= 200;
    if (x_row)
      h = Eigen::Matrix<double, 6, 1>::Unit(3) * 0.5;
    else
      h[3] = 0.0;
    const double r = rng.Uniform(-0.1, 0.1), w = x_row ? x_row_weight : 1.0;
    g.H_0 += h * h.transpose();
    g.z_0 += h * r;
    g.H_g += w * h * h.transpose();
    g.z_g += w * h * r;
  }
  return g;
}

TEST(GncTest, RangeScaledBoundKeepsAFarPointsLargerResidual) {
  GncParams p;
  p.noise_bound_m = 0.15;
  p.noise_bound_per_range = 0.0;
  const std::vector<double> r = {0.2, 0.2, -0.05}, ranges = {5.0, 60.0, 60.0};
  EXPECT_EQ(RangeScaledResiduals(r, ranges, p), r);  // kappa 0: one bound for all
  p.noise_bound_per_range = 0.003;
  const std::vector<double> s = RangeScaledResiduals(r, ranges, p);
  EXPECT_NEAR(s[0], 0.2 * 0.15 / std::sqrt(0.0225 + 0.015 * 0.015), 1e-12);  // 5 m: c_k = 0.151 m
  EXPECT_NEAR(s[1], 0.2 * 0.15 / std::sqrt(0.0225 + 0.18 * 0.18), 1e-12);    // 60 m: c_k = 0.234 m
  EXPECT_NEAR(s[2], -0.05 * 0.15 / std::sqrt(0.0225 + 0.18 * 0.18), 1e-12);
  // At the converged TLS loss the far point's 0.2 m is an inlier, the near one's an outlier.
  EXPECT_EQ(GncReweighting::TlsWeight(s[1], p.noise_bound_m, 1e4), 1.0);
  EXPECT_EQ(GncReweighting::TlsWeight(s[0], p.noise_bound_m, 1e4), 0.0);
}

TEST(GncTest, GuardRestoresOnlyTheDirectionsGncEmptied) {
  GuardRows g = MakeGuardRows(0.0);  // GNC cut every row along x
  const Eigen::Matrix<double, 6, 6> H_before = g.H_g;
  EXPECT_EQ(GuardWeakDirections(g.H_0, g.z_0, 0.5, g.H_g, g.z_g), 1);
  EXPECT_LT((g.H_g - g.H_0).norm(), 1e-9 * g.H_0.norm());  // x's rows are orthogonal to the others
  EXPECT_LT((g.z_g - g.z_0).norm(), 1e-9 * g.z_0.norm());
  EXPECT_GT((H_before - g.H_0).norm(), 1.0);

  GuardRows kept = MakeGuardRows(0.6);  // 60 % kept along x: above the bound, nothing changes
  const GuardRows before = kept;
  EXPECT_EQ(GuardWeakDirections(kept.H_0, kept.z_0, 0.5, kept.H_g, kept.z_g), 0);
  EXPECT_EQ(kept.H_g, before.H_g);
  EXPECT_EQ(kept.z_g, before.z_g);
  // The same rows at a guard of 0.7 restore x; off (0) restores nothing.
  EXPECT_EQ(GuardWeakDirections(kept.H_0, kept.z_0, 0.0, kept.H_g, kept.z_g), 0);
  EXPECT_EQ(GuardWeakDirections(kept.H_0, kept.z_0, 0.7, kept.H_g, kept.z_g), 1);
  EXPECT_LT((kept.H_g - kept.H_0).norm(), 1e-9 * kept.H_0.norm());
}

}  // namespace
}  // namespace pgff

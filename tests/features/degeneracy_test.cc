// The degeneracy-aware information (issue 22, features/degeneracy.h) on synthetic scenes whose
// unconstrained directions are known: two parallel walls leave the translation along them, the vertical
// translation and the rotation about the wall normal free.
#include "pgff/features/degeneracy.h"

#include <gtest/gtest.h>

#include "pgff/common/rng.h"
#include "pgff/features/pgff_weighting.h"
#include "pgff/lie/so3.h"
#include "pgff/odometry/iekf.h"

namespace pgff {
namespace {

// Points (world) uniformly on the planes coordinate[axis] = side * half[axis] of the box with these half
// extents, for the listed faces.
std::vector<Eigen::Vector3d> FacePoints(Rng& rng, const Eigen::Vector3d& half,
                                        const std::vector<std::pair<int, double>>& faces, int per_face) {
  std::vector<Eigen::Vector3d> points;
  for (const auto& [axis, side] : faces) {
    for (int i = 0; i < per_face; ++i) {
      Eigen::Vector3d p(rng.Uniform(-half.x(), half.x()), rng.Uniform(-half.y(), half.y()),
                        rng.Uniform(-half.z(), half.z()));
      p[axis] = side * half[axis];
      points.push_back(p);
    }
  }
  return points;
}

// Long enough that the walls' own rotation information is anisotropic (roll/yaw = z^2/x^2 ~ 0.1) yet above
// rho = 0.02: only the truly free directions may be removed.
const Eigen::Vector3d kCorridorHalf(8.0, 2.0, 2.5);
const std::vector<std::pair<int, double>> kTwoWalls = {{1, -1.0}, {1, 1.0}};
const std::vector<std::pair<int, double>> kWallsAndFloor = {{1, -1.0}, {1, 1.0}, {2, -1.0}};
const std::vector<std::pair<int, double>> kRoom = {{0, -1.0}, {0, 1.0}, {1, -1.0}, {1, 1.0}, {2, -1.0}, {2, 1.0}};

struct Scan {
  Eigen::Matrix3d R_world_imu = lie::RotationFromRollPitchYaw(0.0, 0.0, 0.3);  // the walls are not IMU axes
  Eigen::Vector3d p_world_imu = Eigen::Vector3d(0.7, 0.2, 0.1);
  std::vector<Eigen::Vector3d> points_world, points_imu;
};

Scan MakeScan(const Eigen::Vector3d& half, const std::vector<std::pair<int, double>>& faces, std::uint64_t seed) {
  Rng rng(seed);
  Scan s;
  s.points_world = FacePoints(rng, half, faces, 1500);
  for (const Eigen::Vector3d& p : s.points_world) s.points_imu.push_back(s.R_world_imu.transpose() * (p - s.p_world_imu));
  return s;
}

DegeneracyMap MapOf(const Scan& s, double weak_ratio = 0.02) {
  SurpriseParams knn;  // the scan's own normals (eq 3 on the scan)
  knn.neighbourhood = SurpriseNeighbourhood::kKnn;
  const SurpriseResult surprise = ComputeSurprise(s.points_imu, knn, true);
  return MakeDegeneracyMap(ScanGeometricInformation(s.points_imu, surprise, {}, s.R_world_imu, DegeneracyParams{}),
                           weak_ratio);
}

Eigen::Matrix3d Translation(const DegeneracyMap& m) { return m.T.bottomRightCorner<3, 3>(); }
Eigen::Matrix3d Rotation(const DegeneracyMap& m) { return m.T.topLeftCorner<3, 3>(); }

TEST(DegeneracyTest, TwoParallelWallsRemoveTheTranslationAlongThemAndVertically) {
  const DegeneracyMap m = MapOf(MakeScan(kCorridorHalf, kTwoWalls, 1));
  const Eigen::Matrix3d Q = Translation(m);
  // The walls' normal (world y) keeps all of its information; x (along the walls) and z (up) keep none.
  EXPECT_NEAR((Q * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-6);
  EXPECT_LT((Q * Eigen::Vector3d::UnitX()).norm(), 1e-3);
  EXPECT_LT((Q * Eigen::Vector3d::UnitZ()).norm(), 1e-3);
  EXPECT_LT(m.min_scale, 1e-3);
}

TEST(DegeneracyTest, TwoParallelWallsRemoveTheRotationAboutTheirNormalInTheBodyFrame) {
  const Scan s = MakeScan(kCorridorHalf, kTwoWalls, 2);
  const Eigen::Matrix3d Q = Rotation(MapOf(s));
  // Rotating about the wall normal slides the walls in their own plane; about the other two axes it tilts
  // them. The rotation block is in the body frame (dtheta), so the free axis is R^T y.
  const Eigen::Vector3d normal_imu = s.R_world_imu.transpose() * Eigen::Vector3d::UnitY();
  EXPECT_LT((Q * normal_imu).norm(), 1e-3);
  const Eigen::Vector3d along_imu = s.R_world_imu.transpose() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR((Q * along_imu - along_imu).norm(), 0.0, 1e-3);
}

TEST(DegeneracyTest, AFloorRestoresTheVerticalButNotTheAxis) {
  const Eigen::Matrix3d Q = Translation(MapOf(MakeScan(kCorridorHalf, kWallsAndFloor, 3)));
  EXPECT_NEAR((Q * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-3);
  EXPECT_NEAR((Q * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-3);
  // Neighbourhoods across the wall-floor edges tilt a few normals towards x: at most 1 % of the update's
  // information along the axis is left.
  EXPECT_LT((Q * Eigen::Vector3d::UnitX()).squaredNorm(), 0.01);
}

TEST(DegeneracyTest, AClosedRoomKeepsEveryDirection) {
  const DegeneracyMap m = MapOf(MakeScan(Eigen::Vector3d(6, 4, 2), kRoom, 4));
  EXPECT_GT(m.min_scale, 0.99);
  EXPECT_LT((m.T - InformationMap::Identity()).cwiseAbs().maxCoeff(), 0.01);
}

TEST(DegeneracyTest, TheGateRampsBelowRhoTimesTheStrongestDirection) {
  // Eigenvalues 0, 0.5, 3 and 100 (two blocks) with rho = 0.02: s = min(1, l / (rho l_max)) = 0, 0.25, 1.
  Eigen::Vector3d scales;
  const Eigen::Matrix3d Q = WeakDirectionMap(Eigen::Vector3d(100.0, 0.5, 0.0).asDiagonal(), 0.02, &scales);
  EXPECT_NEAR(scales[0], 0.0, 1e-12);
  EXPECT_NEAR(scales[1], 0.25, 1e-12);
  EXPECT_NEAR(scales[2], 1.0, 1e-12);
  EXPECT_NEAR(Q(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(Q(1, 1), 0.25, 1e-12);
  EXPECT_NEAR(Q(2, 2), 0.0, 1e-12);
  const Eigen::Matrix3d kept = WeakDirectionMap(Eigen::Vector3d(100.0, 3.0, 2.0).asDiagonal(), 0.02);
  EXPECT_NEAR((kept - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

state::Cov PriorCovariance() {
  state::Cov P = state::Cov::Identity() * 1e-4;
  P.block<3, 3>(state::kPos, state::kPos) *= 100.0;  // 0.1 m std
  return P;
}

TEST(DegeneracyTest, TheUpdateKeepsThePriorInTheDirectionsTheMapRemoves) {
  // A closed room constrains everything; a map that removes world x leaves the prior's x error in place
  // while y and z are corrected as without it.
  const Scan s = MakeScan(Eigen::Vector3d(6, 4, 2), kRoom, 5);
  LocalMap map{LocalMapParams{}};
  Rng rng(6);
  map.Insert(FacePoints(rng, Eigen::Vector3d(6, 4, 2), kRoom, 6000));
  NavState prior;
  prior.R_world_imu = s.R_world_imu;
  prior.p_world_imu = s.p_world_imu + Eigen::Vector3d(0.08, -0.06, 0.05);
  InformationMap drop_x = InformationMap::Identity();
  drop_x(state::kPos, state::kPos) = 0.0;
  const IteratedEkf iekf(IekfParams{}, GncParams{}, false);
  const IekfResult plain = iekf.Update(prior, PriorCovariance(), s.points_imu, {}, map);
  const IekfResult mapped = iekf.Update(prior, PriorCovariance(), s.points_imu, {}, map, &drop_x);
  EXPECT_LT((plain.state.p_world_imu - s.p_world_imu).norm(), 3e-3);
  EXPECT_NEAR(mapped.state.p_world_imu.x() - s.p_world_imu.x(), 0.08, 3e-3);
  EXPECT_NEAR(mapped.state.p_world_imu.y() - s.p_world_imu.y(), 0.0, 3e-3);
  EXPECT_NEAR(mapped.state.p_world_imu.z() - s.p_world_imu.z(), 0.0, 3e-3);
}

TEST(DegeneracyTest, PgffWeightingGivesTheMapOnlyInProjectModeAndLeavesTheWeightsAlone) {
  const Scan s = MakeScan(kCorridorHalf, kWallsAndFloor, 7);
  LocalMap map{LocalMapParams{}};
  map.Insert(s.points_world);
  NavState prior;
  prior.R_world_imu = s.R_world_imu;
  prior.p_world_imu = s.p_world_imu;
  DegeneracyParams off, project;
  off.mode = DegeneracyMode::kOff;
  PgffWeighting literal(SurpriseParams{}, ConsensusParams{}, 9, off);
  PgffWeighting aware(SurpriseParams{}, ConsensusParams{}, 9, project);
  WeightingDiagnostics d_literal, d_aware;
  const std::vector<double> w_literal = literal.Compute(s.points_imu, prior, PriorCovariance(), map, d_literal);
  const std::vector<double> w_aware = aware.Compute(s.points_imu, prior, PriorCovariance(), map, d_aware);
  EXPECT_EQ(w_literal, w_aware);
  EXPECT_EQ(literal.LastInformationMap(), nullptr);
  ASSERT_NE(aware.LastInformationMap(), nullptr);
  const Eigen::Matrix3d Q = aware.LastInformationMap()->bottomRightCorner<3, 3>();
  EXPECT_LT((Q * Eigen::Vector3d::UnitX()).squaredNorm(), 0.01);
  EXPECT_NEAR(Q(1, 1), 1.0, 1e-3);
  EXPECT_STREQ(d_aware.note, "degenerate direction");
}

}  // namespace
}  // namespace pgff

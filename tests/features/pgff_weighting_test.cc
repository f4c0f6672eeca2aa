#include "pgff/features/pgff_weighting.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "pgff/features/consensus.h"
#include "pgff/features/surprise.h"

namespace pgff {
namespace {

double Mean(const std::vector<double>& v, const std::vector<std::size_t>& idx) {
  double s = 0.0;
  for (std::size_t i : idx) s += v[i];
  return s / idx.size();
}

// A 20 x 20 m floor sampled every 0.25 m and a short post (0.1 m steps from 0.3 to 0.9 m) at the origin:
// a small linear feature inside a planar region (the paper's "corner in a planar wall region").
std::vector<Eigen::Vector3d> FloorWithPole(std::vector<std::size_t>& pole,
                                           std::vector<std::size_t>& far_floor) {
  std::vector<Eigen::Vector3d> pts;
  for (double x = -10; x <= 10; x += 0.25) {
    for (double y = -10; y <= 10; y += 0.25) {
      if (std::hypot(x, y) > 6.0) far_floor.push_back(pts.size());
      pts.emplace_back(x, y, 0.0);
    }
  }
  for (double z = 0.3; z <= 0.9; z += 0.1) {
    pole.push_back(pts.size());
    pts.emplace_back(0.02, 0.03, z);
  }
  return pts;
}

TEST(SurpriseTest, APoleInAPlanarRegionIsMoreSurprisingThanTheFloor) {
  std::vector<std::size_t> pole, far_floor;
  const auto pts = FloorWithPole(pole, far_floor);
  SurpriseParams knn;  // eq 3 on the scan (the default, map, needs a LocalMap: surprise_map.h)
  knn.neighbourhood = SurpriseNeighbourhood::kKnn;
  const SurpriseResult r = ComputeSurprise(pts, knn);
  const double pole_s = Mean(r.surprise, pole), floor_s = Mean(r.surprise, far_floor);
  std::cout << "S: pole " << pole_s << ", floor " << floor_s << "\n";
  // The floor's points all look alike (S ~ 0); the pole is linear amid planar voxels.
  EXPECT_GT(pole_s, 0.25);
  EXPECT_LT(floor_s, 0.03);
  EXPECT_GT(pole_s, 10 * floor_s);
  for (double s : r.surprise) EXPECT_GE(s, 0.0);
  // Flat neighbourhoods have no scatter (l3 = 0); 20 neighbours on a square grid are not isotropic in the
  // plane, so their share of planarity vs linearity varies with the cut.
  for (std::size_t i : far_floor) EXPECT_LT(r.descriptors[i][2], 1e-6);
  for (std::size_t i : pole) EXPECT_GT(r.descriptors[i][0] + r.descriptors[i][2], 0.5);  // not planar
  for (std::size_t i : pole) {
    EXPECT_NEAR(r.descriptors[i].sum(), 1.0, 1e-4);            // l1 / (l1 + eps) with l1 ~ 0.03 m^2
    EXPECT_DOUBLE_EQ(r.weight[i], 1.0 + 2.0 * r.surprise[i]);  // eq 10, alpha_S = 2
  }
}

// neighbourhood = cells: the descriptor must be that of the covariance of exactly the points in the 27
// cells around the point's own (brute force here), and the pole must still stand out of the floor.
TEST(SurpriseTest, CellsNeighbourhoodIsTheCovarianceOfThe27CellsAndFindsThePole) {
  SurpriseParams params;
  params.neighbourhood = SurpriseNeighbourhood::kCells;
  params.cell_size_m = 0.5;
  std::vector<Eigen::Vector3d> cloud;
  std::uint64_t state = 12345;
  const auto uniform = [&state] {  // a small LCG: the test needs no pgff RNG to be correct
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 400; ++i)
    cloud.emplace_back(100.0 + 3 * uniform(), -50.0 + 3 * uniform(), 2.0 + 0.4 * uniform());
  const SurpriseResult r = ComputeSurprise(cloud, params);
  const auto cell = [](const Eigen::Vector3d& q) {
    return Eigen::Vector3i((q / 0.5).array().floor().cast<int>());
  };
  for (std::size_t i = 0; i < cloud.size(); i += 37) {
    std::vector<Eigen::Vector3d> nb;
    for (const Eigen::Vector3d& q : cloud) {
      if ((cell(q) - cell(cloud[i])).cwiseAbs().maxCoeff() <= 1) nb.push_back(q);
    }
    ASSERT_GE(nb.size(), 3u);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& q : nb) mean += q;
    mean /= static_cast<double>(nb.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& q : nb) C += (q - mean) * (q - mean).transpose();
    C /= static_cast<double>(nb.size());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
    const Eigen::Vector3d l = eig.eigenvalues();
    const Descriptor expected = DescriptorFromEigenvalues(l[2], l[1], l[0], params.epsilon);
    EXPECT_NEAR((r.descriptors[i] - expected).norm(), 0.0, 1e-9) << "point " << i;
  }
  std::vector<std::size_t> pole, far_floor;
  const auto pts = FloorWithPole(pole, far_floor);
  const SurpriseResult rp = ComputeSurprise(pts, params);
  const double pole_s = Mean(rp.surprise, pole), floor_s = Mean(rp.surprise, far_floor);
  std::cout << "cells: S pole " << pole_s << ", floor " << floor_s << "\n";
  // Less contrast than k-NN (measured 0.157 vs 0.051 here, k-NN 0.82 vs 0.015): the pole's lower cells also
  // hold 2 x 2 floor points and their 27-cell neighbourhood is mostly floor; the floor's S comes from its
  // border, where the cells are cut. The cost of the speed, documented with the option.
  EXPECT_GT(pole_s, 0.1);
  EXPECT_GT(pole_s, 2.5 * floor_s);
}

TEST(SurpriseTest, KlIsZeroAtTheRegionalMeanAndPositiveAway) {
  const Descriptor a(0.2, 0.7, 0.1);
  EXPECT_EQ(KlSurprise(a, a, 1e-6), 0.0);
  EXPECT_GT(KlSurprise(Descriptor(0.9, 0.05, 0.05), a, 1e-6), 0.5);
  const Descriptor d = DescriptorFromEigenvalues(3.0, 2.0, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(d.sum(), 1.0);
  EXPECT_DOUBLE_EQ(d[0], 1.0 / 3.0);
}

// A map with a floor, one long wall (y = 3) and a row of identical pillars (x = 0, 2, 4, ..., y = -2).
struct ConsensusScene {
  LocalMap map{LocalMapParams{}};
  std::vector<Eigen::Vector3d> points;
  std::vector<std::size_t> wall, pillars, ghost;
};

void AddPillar(std::vector<Eigen::Vector3d>& pts, double cx, double cy, double step) {
  for (double z = 0.2; z < 2.5; z += step) {
    for (int a = 0; a < 24; ++a)
      pts.emplace_back(cx + 0.15 * std::cos(a * M_PI / 12), cy + 0.15 * std::sin(a * M_PI / 12), z);
  }
}

ConsensusScene MakeConsensusScene() {
  ConsensusScene s;
  std::vector<Eigen::Vector3d> map_points;
  for (double x = -12; x <= 22; x += 0.1) {
    for (double z = 0; z < 3; z += 0.1) map_points.emplace_back(x, 3.0, z);
  }
  for (double x = 0; x <= 20; x += 2.0) AddPillar(map_points, x, -2.0, 0.05);
  s.map.Insert(map_points);
  for (double x = 1; x <= 15; x += 0.5) {
    for (double z = 0.5; z < 2.5; z += 0.5) {
      s.wall.push_back(s.points.size());
      s.points.emplace_back(x, 3.0, z);
    }
  }
  for (double x = 4; x <= 12; x += 2.0) {
    for (double z = 0.5; z < 2.5; z += 0.5) {
      s.pillars.push_back(s.points.size());
      s.points.emplace_back(x, -2.15, z);  // the pillars' faces towards the sensor
    }
  }
  for (double z = 0.5; z < 1.8; z += 0.1) {  // a pedestrian the map does not have
    s.ghost.push_back(s.points.size());
    s.points.emplace_back(6.0, 0.5, z);
  }
  return s;
}

PoseCovariance AlongRowUncertainty() {
  PoseCovariance S = PoseCovariance::Zero();
  S.diagonal() << 1e-6, 1e-6, 4e-6, 0.8 * 0.8, 0.03 * 0.03, 0.02 * 0.02;  // uncertain along the row (x)
  return S;
}

// Both correspondence rules: the search per particle, and the plane met at the prior, which a particle that
// may move a point by a voxel or more (the prior spreads 0.8 m along the row) gives up for the search.
TEST(ConsensusTest, UniquePlanesAgreeAliasedPillarsAndMovingObjectsDoNot) {
  const ConsensusScene s = MakeConsensusScene();
  for (const bool at_prior : {false, true}) {
    SCOPED_TRACE(at_prior);
    ConsensusParams params;
    params.correspondence_at_prior = at_prior;
    ParticleConsensus consensus(params, 9);
    const std::vector<bool> all(s.points.size(), true);
    const ConsensusResult r = consensus.Evaluate(s.points, all, NavState{}, AlongRowUncertainty(), s.map);
    const double wall = Mean(r.consensus, s.wall), pillars = Mean(r.consensus, s.pillars),
                 ghost = Mean(r.consensus, s.ghost);
    std::cout << "correspondence at prior " << at_prior << ": C wall " << wall << ", pillars " << pillars
              << ", moving object " << ghost << ", N_eff " << r.n_eff << " -> " << r.n_eff_after << "\n";
    EXPECT_GT(wall, 0.95);
    EXPECT_LT(pillars, wall - 0.3);
    EXPECT_LT(ghost, 0.05);
    for (double c : r.consensus) {
      EXPECT_GE(c, 0.0);
      EXPECT_LE(c, 1.0 + 1e-12);
    }
  }
}

TEST(ConsensusTest, ResamplingTriggersWhenWeightsCollapseAndNeffRecovers) {
  const ConsensusScene s = MakeConsensusScene();
  ConsensusParams params;
  params.adaptive_count = false;
  ParticleConsensus consensus(params, 3);
  const std::vector<bool> all(s.points.size(), true);
  PoseCovariance wide = PoseCovariance::Zero();
  wide.diagonal() << 1e-4, 1e-4, 1e-4, 0.25, 0.25, 0.04;  // 0.5 m: most particles lose the wall
  const ConsensusResult r = consensus.Evaluate(s.points, all, NavState{}, wide, s.map);
  EXPECT_TRUE(r.resampled);
  EXPECT_LT(r.n_eff, params.gamma * params.num_particles);
  EXPECT_GT(r.n_eff_after, r.n_eff);
  PoseCovariance tight = PoseCovariance::Identity() * 1e-8;
  const ConsensusResult calm = consensus.Evaluate(s.points, all, NavState{}, tight, s.map);
  EXPECT_FALSE(calm.resampled);
  EXPECT_GT(calm.n_eff, 0.95 * params.num_particles);
}

TEST(ConsensusTest, AdaptiveParticleCountFollowsTheTrace) {
  ConsensusParams params;
  ParticleConsensus consensus(params, 1);
  PoseCovariance S = PoseCovariance::Identity() * 0.005;  // trace 0.03 -> 50 + 30
  EXPECT_EQ(consensus.ParticleCount(S), 80);
  EXPECT_EQ(consensus.ParticleCount(PoseCovariance::Identity()), params.m_max);
  params.ablation = ConsensusAblation::kNoCoupling;
  EXPECT_EQ(ParticleConsensus(params, 1).ParticleCount(S), params.num_particles);
}

TEST(PgffWeightingTest, SameSeedSameWeightsAndLazyShare) {
  const ConsensusScene s = MakeConsensusScene();
  state::Cov P = state::Cov::Identity() * 1e-4;
  P.topLeftCorner<6, 6>() = AlongRowUncertainty();
  ConsensusParams no_floor;
  no_floor.s_min = 0.0;  // then exactly lazy_fraction of the points are evaluated
  PgffWeighting a(SurpriseParams{}, no_floor, 5), b(SurpriseParams{}, no_floor, 5);
  WeightingDiagnostics da, db;
  const std::vector<double> wa = a.Compute(s.points, NavState{}, P, s.map, da);
  const std::vector<double> wb = b.Compute(s.points, NavState{}, P, s.map, db);
  EXPECT_EQ(wa, wb);
  EXPECT_NEAR(da.share_evaluated, 0.3, 0.01);
  // S_min = 0.05 leaves out the unsurprising wall, by the scan's own surprise (eq 3 on the scan). The map's
  // (the default) does not: its eq-9 means over 1.5 m reach the wall's top and bottom edges, whose map
  // neighbourhoods are line-like (regional a_1D 0.10-0.17 against 0.03-0.06 at the points), which puts half
  // the wall's points above 0.05 (0.024-0.084).
  SurpriseParams knn;
  knn.neighbourhood = SurpriseNeighbourhood::kKnn;
  WeightingDiagnostics dc, dk;
  PgffWeighting(knn, ConsensusParams{}, 5).Compute(s.points, NavState{}, P, s.map, dc);
  PgffWeighting(knn, no_floor, 5).Compute(s.points, NavState{}, P, s.map, dk);
  EXPECT_NEAR(dk.share_evaluated, 0.3, 0.01);
  EXPECT_LT(dc.share_evaluated, dk.share_evaluated);
  for (double w : wa) EXPECT_GE(w, 0.0);
  // The particles change the weights where they evaluate the aliased pillars: with the scan's surprise,
  // which finds them surprising. The map's finds the row of pillars unsurprising (every pillar's 1.5 m
  // region is that pillar: S < 0.05), so its evaluated 30 % is mostly wall.
  const auto weights = [&](const SurpriseParams& surprise, ConsensusAblation ablation) {
    ConsensusParams p = no_floor;
    p.ablation = ablation;
    WeightingDiagnostics d;
    return PgffWeighting(surprise, p, 5).Compute(s.points, NavState{}, P, s.map, d);
  };
  const std::vector<double> w_only_surprise = weights(knn, ConsensusAblation::kNoParticles);
  EXPECT_NE(weights(knn, ConsensusAblation::kNone), w_only_surprise);
  for (double w : w_only_surprise) EXPECT_GE(w, 1.0);  // w = w_S >= 1 without particles
}

}  // namespace
}  // namespace pgff

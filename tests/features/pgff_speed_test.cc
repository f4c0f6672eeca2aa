// The fast paths of the PGFF weighting (issue 22) against the computations they replace: the scan's k-NN
// (eq 3) against a brute-force ranking, the consensus's
// planes reused from the prior pose against the search per particle and point, eq 9's block-wise ball sum
// against a brute-force sum over every voxel, and both whatever the thread count.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <numeric>
#include <tuple>

#include "pgff/common/rng.h"
#include "pgff/features/consensus.h"
#include "pgff/features/pgff_weighting.h"
#include "pgff/features/surprise.h"
#include "scan_knn.h"

namespace pgff {
namespace {

// A room corner with clutter: a 12 x 12 m floor, two walls and a box of scattered points, sampled every
// 0.1 m (0.5 m map voxels get planes; the clutter's voxels are not planar, and gaps leave empty voxels).
std::vector<Eigen::Vector3d> RoomWithClutter(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> pts;
  for (double a = -6.0; a <= 6.0; a += 0.1) {
    for (double b = -6.0; b <= 6.0; b += 0.1) {
      if (std::abs(a) < 1.0 && std::abs(b - 2.0) < 0.5) continue;  // a hole in the floor
      pts.emplace_back(a, b, 0.01 * rng.Gaussian());
    }
    for (double z = 0.0; z <= 3.0; z += 0.1) {
      pts.emplace_back(6.0 + 0.01 * rng.Gaussian(), a, z);
      pts.emplace_back(a, -6.0 + 0.01 * rng.Gaussian(), z);
    }
  }
  for (int k = 0; k < 600; ++k)
    pts.emplace_back(rng.Uniform(1.0, 2.5), rng.Uniform(1.0, 2.5), rng.Uniform(0.0, 1.5));
  return pts;
}

// Scan points in the IMU frame near the room's surfaces, some off them by up to 0.3 m (so that the
// particles' points fall in empty voxels and the face neighbours are searched) and some in the hole.
std::vector<Eigen::Vector3d> ScanPoints(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 1500; ++k) {
    const double a = rng.Uniform(-5.9, 5.9), b = rng.Uniform(-5.9, 5.9), off = rng.Uniform(-0.3, 0.3);
    switch (k % 4) {
      case 0:
        pts.emplace_back(a, b, off);
        break;
      case 1:
        pts.emplace_back(6.0 + off, a, rng.Uniform(0.0, 3.0));
        break;
      case 2:
        pts.emplace_back(a, -6.0 + off, rng.Uniform(0.0, 3.0));
        break;
      default:
        pts.emplace_back(rng.Uniform(-1.0, 1.0), rng.Uniform(1.5, 2.5), off);
        break;
    }
  }
  return pts;
}

struct ConsensusScene {
  LocalMap map{LocalMapParams{}};
  std::vector<Eigen::Vector3d> points_imu = ScanPoints(7);
  std::vector<bool> evaluate = std::vector<bool>(points_imu.size(), true);
  NavState prior;
  PoseCovariance Sigma = PoseCovariance::Zero();

  explicit ConsensusScene(double sigma_pos_m) {
    map.Insert(RoomWithClutter(3));
    prior.p_world_imu = Eigen::Vector3d(0.013, -0.021, 0.004);  // off the voxel grid
    Sigma.diagonal() << Eigen::Vector3d::Constant(std::pow(0.2 * sigma_pos_m, 2)),
        Eigen::Vector3d::Constant(sigma_pos_m * sigma_pos_m);
  }
  ConsensusResult Run(bool reuse_prior_planes, std::uint64_t seed = 11, bool at_prior = false,
                      bool settle = true) const {
    ConsensusParams params;
    params.reuse_prior_planes = reuse_prior_planes;
    params.correspondence_at_prior = at_prior;
    params.settle_votes = settle;
    ParticleConsensus consensus(params, seed);
    return consensus.Evaluate(points_imu, evaluate, prior, Sigma, map);
  }
};

void ExpectSameConsensus(const ConsensusResult& a, const ConsensusResult& b) {
  ASSERT_EQ(a.consensus.size(), b.consensus.size());
  for (std::size_t i = 0; i < a.consensus.size(); ++i) EXPECT_EQ(a.consensus[i], b.consensus[i]) << i;
  EXPECT_EQ(a.n_eff, b.n_eff);
  EXPECT_EQ(a.n_eff_after, b.n_eff_after);
  EXPECT_EQ(a.resampled, b.resampled);
  EXPECT_EQ(a.num_particles, b.num_particles);
}

// Prior spreads from IMU-like (1 mm) to one that moves many points into other voxels (5 cm).
TEST(ConsensusFastPathTest, ReusedPriorPlanesGiveTheLiteralSearchsConsensus) {
  for (const double sigma_pos_m : {0.001, 0.01, 0.05}) {
    SCOPED_TRACE(sigma_pos_m);
    const ConsensusScene scene(sigma_pos_m);
    const ConsensusResult fast = scene.Run(true), literal = scene.Run(false);
    ExpectSameConsensus(fast, literal);
    // The scene is not trivial: some points have a plane for every particle, some for none, some split.
    int zero = 0, one = 0, split = 0;
    for (double c : fast.consensus) (c < 1e-9 ? zero : c > 1.0 - 1e-9 ? one : split) += 1;
    std::cout << "sigma " << sigma_pos_m << " m: C = 0 " << zero << ", C = 1 " << one << ", between " << split
              << "\n";
    EXPECT_GT(zero, 20);
    EXPECT_GT(one, 300);
    if (sigma_pos_m >= 0.01) {
      EXPECT_GT(split, 20);
    }
  }
}

// correspondence_at_prior: with the particles within a tiny spread of the prior (inside every point's
// voxel, the faces in the same order) the fixed correspondence gives the search's votes, and its
// consensus to rounding (its distances are an affine function of the pose, PriorPlanes::fixed_terms,
// which rounds differently from transforming each point: a flipped vote would move C by ~1/M); at a 5 cm
// spread, particles that move points across faces make it differ (it is not the same estimator).
TEST(ConsensusFastPathTest, CorrespondenceAtPriorEqualsTheSearchForATinySpread) {
  const ConsensusScene tiny(1e-7);
  {
    const ConsensusResult a = tiny.Run(true, 11, true), b = tiny.Run(false);
    ASSERT_EQ(a.consensus.size(), b.consensus.size());
    int compared = 0;
    for (std::size_t i = 0; i < a.consensus.size(); ++i) {
      EXPECT_EQ(std::isfinite(a.consensus[i]), std::isfinite(b.consensus[i])) << i;
      if (!std::isfinite(b.consensus[i])) continue;
      EXPECT_NEAR(a.consensus[i], b.consensus[i], 1e-12) << i;
      ++compared;
    }
    EXPECT_GT(compared, 300);
    EXPECT_NEAR(a.n_eff, b.n_eff, 1e-9);
    EXPECT_EQ(a.resampled, b.resampled);
    EXPECT_EQ(a.num_particles, b.num_particles);
  }
  // At 10 um a few points lie closer than that to a face: their planes differ for a few particles, which
  // moves the weights of eq 14 by rounding-level amounts.
  const ConsensusScene small(1e-5);
  const ConsensusResult a = small.Run(true, 11, true), b = small.Run(false);
  for (std::size_t i = 0; i < a.consensus.size(); ++i) {
    if (std::isfinite(b.consensus[i])) {
      EXPECT_NEAR(a.consensus[i], b.consensus[i], 1e-9) << i;
    }
  }
  const ConsensusScene wide(0.05);
  const ConsensusResult fixed = wide.Run(true, 11, true), literal = wide.Run(false);
  int differ = 0;
  for (std::size_t i = 0; i < fixed.consensus.size(); ++i)
    differ += std::isfinite(fixed.consensus[i]) && fixed.consensus[i] != literal.consensus[i] ? 1 : 0;
  EXPECT_GT(differ, 0);
}

// settle_votes: the points no particle can move across tau_c (or out of their voxel) vote once. Their
// votes are those of the pass per particle, so C moves only by the rounding of the particle weights (their
// cost is a quadratic form, summed in another order); a vote flipped by a wrong bound would move C by ~1/M.
TEST(ConsensusFastPathTest, SettledVotesAreThoseOfThePassPerParticle) {
  for (const double sigma_pos_m : {0.001, 0.01, 0.05}) {
    SCOPED_TRACE(sigma_pos_m);
    const ConsensusScene scene(sigma_pos_m);
    const ConsensusResult settled = scene.Run(true, 11, true, true), each = scene.Run(true, 11, true, false);
    ASSERT_EQ(settled.consensus.size(), each.consensus.size());
    for (std::size_t i = 0; i < settled.consensus.size(); ++i) {
      EXPECT_EQ(std::isfinite(settled.consensus[i]), std::isfinite(each.consensus[i])) << i;
      if (std::isfinite(each.consensus[i])) {
        EXPECT_NEAR(settled.consensus[i], each.consensus[i], 1e-12) << i;
      }
    }
    EXPECT_NEAR(settled.n_eff, each.n_eff, 1e-9);
    EXPECT_EQ(settled.resampled, each.resampled);
    EXPECT_EQ(each.settled, 0u);
    EXPECT_EQ(scene.Run(false).settled, 0u);  // the literal search votes every point per particle
    std::cout << "sigma " << sigma_pos_m << " m: " << settled.settled << " of " << settled.evaluated
              << " points settled\n";
    // A millimetre prior settles nearly every point; at 5 cm particles move points across voxel faces.
    if (sigma_pos_m == 0.001) {
      EXPECT_GT(settled.settled, settled.evaluated * 9 / 10);
    }
    if (sigma_pos_m == 0.05) {
      EXPECT_LT(settled.settled, settled.evaluated / 2);
    }
  }
}

TEST(ConsensusFastPathTest, ConsensusDoesNotDependOnTheThreadCount) {
  const ConsensusScene scene(0.01);
  for (const bool at_prior : {false, true}) {
    SCOPED_TRACE(at_prior);
    ConsensusResult one_thread;
    {
      const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
      one_thread = scene.Run(true, 11, at_prior);
    }
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    ExpectSameConsensus(one_thread, scene.Run(true, 11, at_prior));
  }
}

// Eq 9 by brute force: every voxel of the point set within r_v of the point's voxel, in a fixed order.
std::vector<Descriptor> BruteForceRegional(const std::vector<Eigen::Vector3d>& points,
                                           const std::vector<Descriptor>& a, const SurpriseParams& p) {
  std::map<std::tuple<int, int, int>, std::pair<Descriptor, int>> voxels;  // eq 8: sum and count
  const auto voxel_of = [&](const Eigen::Vector3d& q) {
    const Eigen::Vector3i v = (q / p.voxel_size_m).array().floor().cast<int>();
    return std::make_tuple(v.x(), v.y(), v.z());
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto& [sum, count] = voxels.try_emplace(voxel_of(points[i]), Descriptor::Zero(), 0).first->second;
    sum += a[i];
    ++count;
  }
  std::vector<Descriptor> out;
  for (const Eigen::Vector3d& q : points) {
    const auto [x, y, z] = voxel_of(q);
    Descriptor numerator = Descriptor::Zero();
    double denominator = 0.0;
    for (const auto& [v, sum_count] : voxels) {
      const int d2 = (std::get<0>(v) - x) * (std::get<0>(v) - x) +
                     (std::get<1>(v) - y) * (std::get<1>(v) - y) +
                     (std::get<2>(v) - z) * (std::get<2>(v) - z);
      if (d2 > p.region_radius_voxels * p.region_radius_voxels) continue;
      const double g = std::exp(-d2 / (2.0 * p.sigma_r_voxels * p.sigma_r_voxels));
      numerator += g * sum_count.first;
      denominator += g * sum_count.second;
    }
    out.push_back(numerator / denominator);
  }
  return out;
}

// r_v = 3 takes the block-wise path, 5 the probe per block (beyond the neighbour blocks).
TEST(SurpriseFastPathTest, RegionalMeanEqualsTheBruteForceBallSum) {
  const std::vector<Eigen::Vector3d> points = ScanPoints(5);
  for (const SurpriseNeighbourhood neighbourhood :
       {SurpriseNeighbourhood::kKnn, SurpriseNeighbourhood::kCells}) {
    for (const int r_v : {3, 5}) {
      SCOPED_TRACE(r_v);
      SurpriseParams params;
      params.neighbourhood = neighbourhood;
      params.region_radius_voxels = r_v;
      const SurpriseResult r = ComputeSurprise(points, params);
      const std::vector<Descriptor> expected = BruteForceRegional(points, r.descriptors, params);
      double spread = 0.0;  // the regional means differ from point to point: the test sees the ball
      for (std::size_t i = 0; i < points.size(); ++i) {
        EXPECT_LT((r.regional[i] - expected[i]).norm(), 1e-12) << i;
        spread = std::max(spread, (expected[i] - expected[0]).norm());
        EXPECT_DOUBLE_EQ(r.surprise[i],
                         r.surprise[i] > 0.0 ? KlSurprise(r.descriptors[i], r.regional[i], 1e-6) : 0.0);
      }
      EXPECT_GT(spread, 0.05);
    }
  }
}

TEST(SurpriseFastPathTest, SurpriseDoesNotDependOnTheThreadCount) {
  const std::vector<Eigen::Vector3d> points = ScanPoints(5);
  for (const SurpriseNeighbourhood neighbourhood :
       {SurpriseNeighbourhood::kKnn, SurpriseNeighbourhood::kCells}) {
    SurpriseParams params;
    params.neighbourhood = neighbourhood;
    SurpriseResult one_thread;
    {
      const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
      one_thread = ComputeSurprise(points, params);
    }
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    const SurpriseResult two_threads = ComputeSurprise(points, params);
    EXPECT_EQ(one_thread.surprise, two_threads.surprise);
    EXPECT_EQ(one_thread.points_without_neighbours, two_threads.points_without_neighbours);
    for (std::size_t i = 0; i < points.size(); ++i)
      EXPECT_EQ(one_thread.regional[i], two_threads.regional[i]);
  }
}

// Eq 3's neighbourhood by brute force: every point ranked by (squared distance in double, index), the k
// nearest within the radius (inclusive) kept.
std::vector<std::uint32_t> BruteForceKnn(const std::vector<Eigen::Vector3d>& points, std::size_t i, int k,
                                         double radius_m) {
  std::vector<std::pair<double, std::uint32_t>> ranked;
  if (!points[i].allFinite()) return {};
  for (std::size_t j = 0; j < points.size(); ++j) {
    const double d2 = (points[j] - points[i]).squaredNorm();
    if (points[j].allFinite() && d2 <= radius_m * radius_m)
      ranked.emplace_back(d2, static_cast<std::uint32_t>(j));
  }
  std::sort(ranked.begin(), ranked.end());
  std::vector<std::uint32_t> out;
  for (std::size_t n = 0; n < ranked.size() && n < static_cast<std::size_t>(k); ++n)
    out.push_back(ranked[n].second);
  return out;
}

// ScanPoints plus a sparse far cloud (where the k-th neighbour lies beyond the 3 x 3 x 3 cells and the
// wide window is taken), exact ties (a lattice, whose points have many neighbours at the same distance),
// points alone beyond the radius and a non-finite one.
std::vector<Eigen::Vector3d> KnnTestPoints() {
  std::vector<Eigen::Vector3d> points = ScanPoints(5);
  Rng rng(9);
  for (int n = 0; n < 300; ++n)
    points.emplace_back(rng.Uniform(20.0, 30.0), rng.Uniform(-5.0, 5.0), rng.Uniform(0.0, 3.0));
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y) points.emplace_back(-20.0 + 0.5 * x, 10.0 + 0.5 * y, 1.0);
  points.emplace_back(100.0, 100.0, 100.0);
  points.emplace_back(std::nan(""), 0.0, 0.0);
  points.emplace_back(-100.0, 3.0, 0.0);
  points.emplace_back(-100.5, 3.0, 0.0);
  return points;
}

TEST(ScanKnnTest, NeighboursAreTheBruteForceKNearestWhateverTheCellSize) {
  const std::vector<Eigen::Vector3d> points = KnnTestPoints();
  for (const double cell_m : {0.3, 1.0, 2.5}) {
    for (const int k : {5, 20}) {
      SCOPED_TRACE(::testing::Message() << "cell " << cell_m << " k " << k);
      std::vector<std::vector<std::uint32_t>> found(points.size());
      std::vector<int> calls(points.size(), 0);
      surprise_internal::ForEachScanNeighbourhood(
          points, k, 2.0, cell_m, [&](std::size_t i, const surprise_internal::ScanNeighbourList& n) {
            found[i].assign(n.index, n.index + n.count);
            ++calls[i];
          });
      int full = 0, partial = 0, beyond_window = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        EXPECT_EQ(calls[i], points[i].allFinite() ? 1 : 0) << i;
        const std::vector<std::uint32_t> expected = BruteForceKnn(points, i, k, 2.0);
        EXPECT_EQ(found[i], expected) << i;
        (static_cast<int>(found[i].size()) == k ? full : partial) += 1;
        // the k-th neighbour (or the radius) is beyond one cell: the 3 x 3 x 3 window may not hold it
        const double reach =
            static_cast<int>(expected.size()) == k ? (points[expected.back()] - points[i]).norm() : 2.0;
        if (reach >= cell_m) ++beyond_window;
      }
      EXPECT_GT(full, 1000);  // most have k neighbours, some fewer (the far cloud, the lone points)
      EXPECT_GE(partial, 4);
      if (cell_m < 2.0) {
        EXPECT_GT(beyond_window, 30);  // the wide window is taken
      }
    }
  }
}

// The descriptors of eq 3-6 from the brute-force neighbours, summed in the same order (nearest first).
TEST(ScanKnnTest, KnnDescriptorsEqualTheBruteForceCovariances) {
  const std::vector<Eigen::Vector3d> points = KnnTestPoints();
  SurpriseParams params;
  params.neighbourhood = SurpriseNeighbourhood::kKnn;
  const SurpriseResult r = ComputeSurprise(points, params, true);
  std::size_t isolated = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::vector<std::uint32_t> near = BruteForceKnn(points, i, params.k, params.neighbour_radius_m);
    if (near.size() < 3) {
      ++isolated;
      EXPECT_EQ(r.descriptors[i], Descriptor(0.0, 0.0, 1.0)) << i;
      EXPECT_EQ(r.surprise[i], 0.0) << i;
      continue;
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::uint32_t j : near) mean += points[j];
    mean /= static_cast<double>(near.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (std::uint32_t j : near) C += (points[j] - mean) * (points[j] - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C / static_cast<double>(near.size()));
    const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);
    EXPECT_LT((r.descriptors[i] - DescriptorFromEigenvalues(l[2], l[1], l[0], params.epsilon)).norm(), 1e-9)
        << i;
    EXPECT_GT(std::abs(r.normals[i].dot(eig.eigenvectors().col(0))), 1.0 - 1e-6) << i;
  }
  EXPECT_EQ(r.points_without_neighbours, isolated);
  EXPECT_GE(isolated, 3u);
}

// The lazy mask by a selection against the stable sort it replaces, with many ties (repeated values, the
// zeros of isolated points) and values on both sides of S_min.
TEST(LazyMaskTest, SelectionGivesTheStableSortsMask) {
  Rng rng(4);
  std::vector<double> S(2000);
  for (double& s : S) s = rng.Uniform() < 0.3 ? 0.0 : std::round(rng.Uniform(0.0, 0.2) * 100.0) / 100.0;
  for (const double fraction : {0.1, 0.3, 1.0}) {
    ConsensusParams params;
    params.lazy_fraction = fraction;
    const PgffWeighting weighting(SurpriseParams{}, params, 1);
    std::vector<std::size_t> order(S.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return S[a] > S[b]; });
    std::vector<bool> expected(S.size(), false);
    const auto count = static_cast<std::size_t>(std::llround(fraction * S.size()));
    for (std::size_t k = 0; k < count; ++k) expected[order[k]] = S[order[k]] > params.s_min;
    const std::vector<bool> mask = weighting.LazyMask(S);
    EXPECT_EQ(mask, expected) << fraction;
    EXPECT_GT(std::count(mask.begin(), mask.end(), true), 100);
  }
}

}  // namespace
}  // namespace pgff

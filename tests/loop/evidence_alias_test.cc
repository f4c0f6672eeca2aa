// Issue 21: the evidence of eq 21 discriminates. A true loop and an alias that matched only the aliased
// block are scored frame by frame as the robot drives past the block; frames that see nothing of the old
// region leave the posteriors alone; the odometry prior rejects a one-block alias at creation.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "pgff/loop/evidence.h"
#include "pgff/loop/hypothesis_manager.h"
#include "synthetic_scene.h"

namespace pgff {
namespace {

using loop_test::PlanarPose;
using loop_test::Scene;

// The aliased block: the same boxes around the origin in both worlds (x in [-14, 6]).
std::vector<loop_test::Box> AliasedBlock() {
  Rng rng(1);
  return loop_test::RandomBoxes(rng, {-14, -14}, {6, 14}, 14, 0.0, 3.0);
}

// A world: the aliased block, then unique boxes beyond it (x in [16, 50]) drawn from `seed`.
Scene World(std::uint64_t seed) {
  Rng rng(seed);
  Scene scene;
  scene.AddGround({-30, -30}, {70, 30}, 1.0);
  scene.AddBoxes(AliasedBlock(), 0.4);
  scene.AddBoxes(loop_test::RandomBoxes(rng, {16, -14}, {50, 14}, 18, 0.0, 3.0), 0.4);
  return scene;
}

// The old map of a world as seen from keyframes along y = 0, in the match frame (the world frame here).
std::unique_ptr<RegionMap> OldRegion(const Scene& scene, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3d> origins;
  for (double x = -8.0; x <= 48.0; x += 8.0) {
    const Eigen::Isometry3d T_world_kf = PlanarPose(x, 0.0, 0.0);
    for (const Eigen::Vector3f& p : scene.ScanFrom(T_world_kf, 20.0, rng, 0.5, 0.02))
      points.push_back((T_world_kf * p.cast<double>()).cast<float>());
    origins.push_back(T_world_kf.translation());
  }
  return std::make_unique<RegionMap>(points, origins, 0.3, 1.0);
}

HypothesisParams DeferredParams() {
  HypothesisParams params;
  params.mode = LoopMode::kDeferred;
  params.prior_odometry_drift_fraction = 0.0;  // the residuals alone must decide here
  return params;
}

class AliasTest : public ::testing::Test {
 protected:
  Scene true_world_ = World(2), alias_world_ = World(3);
  std::unique_ptr<RegionMap> true_region_ = OldRegion(true_world_, 20);
  std::unique_ptr<RegionMap> alias_region_ = OldRegion(alias_world_, 21);
  HypothesisParams params_ = DeferredParams();

  // The current scan at x in the true world; both hypotheses place it at its true pose in their old map
  // (the alias registered exactly on the aliased block).
  std::pair<EvidenceResult, EvidenceResult> Score(double x, std::uint64_t seed) const {
    Rng rng(seed);
    const Eigen::Isometry3d T_world_cur = PlanarPose(x, 0.5, 0.05);
    const std::vector<Eigen::Vector3f> scan = true_world_.ScanFrom(T_world_cur, 12.0, rng, 0.5, 0.02);
    return {ComputeEvidence(*true_region_, scan, T_world_cur, params_),
            ComputeEvidence(*alias_region_, scan, T_world_cur, params_)};
  }
};

TEST_F(AliasTest, InsideTheAliasedBlockBothFitAlike) {
  const auto [true_e, alias_e] = Score(-6.0, 5);
  ASSERT_TRUE(true_e.applied);
  ASSERT_TRUE(alias_e.applied);
  EXPECT_GT(alias_e.log_likelihood_ratio, 0.0);  // the alias did match the block
  EXPECT_NEAR(true_e.log_likelihood_ratio, alias_e.log_likelihood_ratio,
              0.25 * std::abs(true_e.log_likelihood_ratio));
}

TEST_F(AliasTest, PastTheBlockTheAliasLosesAndTheTrueLoopGains) {
  const auto [true_e, alias_e] = Score(24.0, 6);
  ASSERT_TRUE(true_e.applied);
  ASSERT_TRUE(alias_e.applied);
  EXPECT_GT(true_e.log_likelihood_ratio, 0.5);
  EXPECT_LT(alias_e.log_likelihood_ratio, -0.5);
}

TEST_F(AliasTest, TrueHypothesisIsCommittedAndTheAliasRejected) {
  HypothesisManager manager(params_);
  manager.Add(1, 0, 0, 10, Eigen::Isometry3d::Identity(), 0.3);  // true
  manager.Add(2, 0, 0, 20, Eigen::Isometry3d::Identity(), 0.3);  // alias
  int frame = 1;
  double x = -6.0;
  for (; x <= 40.0 && manager.Get(1).status == HypothesisStatus::kPending; x += 1.0) {
    const auto [true_e, alias_e] = Score(x, 100 + frame);
    manager.Update(frame++, {{1, true_e.log_likelihood_ratio}, {2, alias_e.log_likelihood_ratio}}, 0.0);
  }
  EXPECT_EQ(manager.Get(1).status, HypothesisStatus::kCommitted) << manager.Get(1).reason;
  EXPECT_EQ(manager.Get(2).status, HypothesisStatus::kRejected) << manager.Get(2).reason;
  // Not while both fitted the block alike (x <= 6): only once the robot saw past it.
  EXPECT_GT(x, 7.0);
  EXPECT_GT(manager.Get(2).resolved_frame, 13);
}

TEST_F(AliasTest, AFrameThatSeesNothingOfTheOldRegionIsNeutral) {
  // Points well above the old map and outside every keyframe's footprint, within the region radius.
  std::vector<Eigen::Vector3f> sky;
  for (float y = -5.0f; y <= 5.0f; y += 0.5f) sky.emplace_back(0.0f, y, 0.0f);
  HypothesisParams params = params_;
  params.evidence_footprint_m = 0.0;
  const Eigen::Isometry3d T_up(Eigen::Translation3d(20.0, 0.0, 15.0));
  const EvidenceResult e = ComputeEvidence(*true_region_, sky, T_up, params);
  EXPECT_FALSE(e.applied);
  EXPECT_EQ(e.num_covered, 0);
  EXPECT_EQ(e.log_likelihood_ratio, 0.0);

  // And in the Bayes step: a frame of zeros leaves every posterior where it was.
  HypothesisManager manager(params_);
  manager.Add(1, 0, 0, 10, Eigen::Isometry3d::Identity(), 0.3);
  manager.Add(2, 0, 0, 20, Eigen::Isometry3d::Identity(), 0.2);
  const double p1 = manager.Posterior(1), p2 = manager.Posterior(2), p0 = manager.NullPosterior();
  manager.Update(1, {{1, e.log_likelihood_ratio}, {2, e.log_likelihood_ratio}}, 0.0);
  EXPECT_NEAR(manager.Posterior(1), p1, 1e-12);
  EXPECT_NEAR(manager.Posterior(2), p2, 1e-12);
  EXPECT_NEAR(manager.NullPosterior(), p0, 1e-12);
}

TEST(EvidenceModelTest, PaperModelLetsAFewOutliersSinkATrueHypothesis) {
  // A synthetic residual stream of a true loop: 95 % fit to 2 cm, 5 % land on surfaces the old map lacks.
  // The literal eq 21 against a uniform null charges each outlier (R / sigma)^2 / 2 nats; the mixture does
  // not, and a stream of 75 % fits (a rotated alias) loses under it.
  HypothesisParams mixture = DeferredParams();
  HypothesisParams paper = mixture;
  paper.evidence_model = EvidenceModel::kPaper;
  const auto frame_log_ratio = [](const HypothesisParams& p, double inlier_share) {
    return inlier_share * PointLogLikelihoodRatio(0.02, p) +
           (1.0 - inlier_share) * PointLogLikelihoodRatio(p.evidence_outlier_range_m, p);
  };
  EXPECT_GT(frame_log_ratio(mixture, 0.95), 0.1);
  EXPECT_LT(frame_log_ratio(paper, 0.95), -10.0);
  EXPECT_LT(frame_log_ratio(mixture, 0.75), -0.05);
}

TEST(OdometryPriorTest, OneBlockAliasIsRejectedAtCreationAndTheTrueLoopKeepsItsPrior) {
  HypothesisParams params = DeferredParams();
  params.prior_odometry_drift_fraction = 0.03;
  params.prior_odometry_min_m = 3.0;
  // 300 m of odometry between the keyframes: sigma 9 m. The true loop moves the query 0.6 m, the alias 43.5 m.
  EXPECT_NEAR(OdometryPriorFactor(0.6, 300.0, params), std::exp(-0.5 * (0.6 / 9.0) * (0.6 / 9.0)), 1e-12);
  const double alias_factor = OdometryPriorFactor(43.5, 300.0, params);
  EXPECT_NEAR(alias_factor, std::exp(-0.5 * (43.5 / 9.0) * (43.5 / 9.0)), 1e-15);
  // Short paths use the floor: 3 m.
  EXPECT_NEAR(OdometryPriorFactor(3.0, 10.0, params), std::exp(-0.5), 1e-12);

  HypothesisManager manager(params);
  manager.Add(1, 0, 0, 10, Eigen::Isometry3d::Identity(), 0.3 * OdometryPriorFactor(0.6, 300.0, params));
  manager.Add(2, 0, 0, 20, Eigen::Isometry3d::Identity(), 0.3 * alias_factor);
  EXPECT_EQ(manager.Get(1).status, HypothesisStatus::kPending);
  EXPECT_EQ(manager.Get(2).status, HypothesisStatus::kRejected);
  EXPECT_EQ(manager.ActiveIds(), std::vector<int>{1});
  EXPECT_NEAR(manager.Posterior(1), 0.3 * OdometryPriorFactor(0.6, 300.0, params), 1e-12);
}

TEST(OdometryPriorTest, OffWhenTheFractionIsZeroOrNotDeferred) {
  HypothesisParams params = DeferredParams();
  EXPECT_EQ(OdometryPriorFactor(43.5, 300.0, params), 1.0);
  params.prior_odometry_drift_fraction = 0.03;
  params.mode = LoopMode::kImmediate;
  EXPECT_EQ(OdometryPriorFactor(43.5, 300.0, params), 1.0);
  params.mode = LoopMode::kDeferred;
  EXPECT_LT(OdometryPriorFactor(43.5, 300.0, params), 1e-4);
}

}  // namespace
}  // namespace pgff

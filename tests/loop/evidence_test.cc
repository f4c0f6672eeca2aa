#include "pgff/loop/evidence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "synthetic_scene.h"

namespace pgff {
namespace {

using loop_test::PlanarPose;
using loop_test::Scene;

Scene BoxScene(std::uint64_t seed) {
  Rng rng(seed);
  Scene scene;
  scene.AddGround({-45, -45}, {45, 45}, 1.0);
  scene.AddBoxes(loop_test::RandomBoxes(rng, {-35, -35}, {35, 35}, 35, 0.0, 3.0), 0.4);
  return scene;
}

TEST(EvidenceTest, PointRatioRewardsFitsAndPenalisesOutliers) {
  const HypothesisParams params;
  EXPECT_GT(PointLogLikelihoodRatio(0.0, params), 0.15);
  EXPECT_LT(PointLogLikelihoodRatio(1.0, params), -0.7);
  // Crossover between one and three sigma.
  EXPECT_GT(PointLogLikelihoodRatio(params.evidence_sigma_m, params), 0.0);
  EXPECT_LT(PointLogLikelihoodRatio(3.0 * params.evidence_sigma_m, params), 0.0);
  // Chance share equal to the true share: the data cannot tell them apart.
  HypothesisParams flat = params;
  flat.evidence_chance_fraction = flat.evidence_inlier_fraction - 1e-12;
  EXPECT_NEAR(PointLogLikelihoodRatio(0.3, flat), 0.0, 1e-9);
}

class EvidenceRegionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Rng rng(11);
    const Eigen::Isometry3d T_world_match = PlanarPose(0.0, 0.0, 0.3);
    region_ = std::make_unique<RegionMap>(scene_.ScanFrom(T_world_match, 40.0, rng, 0.7, 0.02),
                                          std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero()}, 0.3, 1.0);
    T_world_cur_ = PlanarPose(3.0, 0.5, 0.5);
    points_cur_ = scene_.ScanFrom(T_world_cur_, 40.0, rng, 0.7, 0.02);
    T_match_cur_true_ = T_world_match.inverse() * T_world_cur_;
  }
  Scene scene_ = BoxScene(10);
  std::unique_ptr<RegionMap> region_;
  Eigen::Isometry3d T_world_cur_, T_match_cur_true_;
  std::vector<Eigen::Vector3f> points_cur_;
  HypothesisParams params_;
};

TEST_F(EvidenceRegionTest, TruePlacementGainsEvidence) {
  const EvidenceResult e = ComputeEvidence(*region_, points_cur_, T_match_cur_true_, params_);
  ASSERT_TRUE(e.applied);
  EXPECT_EQ(e.num_used, params_.evidence_points);
  EXPECT_GT(e.num_inliers, 0.8 * e.num_covered);  // the calibrated true share is 0.87
  EXPECT_GT(e.log_likelihood_ratio, 0.3);
}

TEST_F(EvidenceRegionTest, WrongPlacementLosesEvidence) {
  Eigen::Isometry3d wrong = T_match_cur_true_;
  wrong.translation() += Eigen::Vector3d(1.2, -0.8, 0.0);
  wrong.linear() = wrong.linear() * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const EvidenceResult e = ComputeEvidence(*region_, points_cur_, wrong, params_);
  ASSERT_TRUE(e.applied);
  EXPECT_LT(e.log_likelihood_ratio, -0.1);
}

TEST_F(EvidenceRegionTest, DifferentPlaceLosesEvidence) {
  Rng rng(12);
  const auto other = BoxScene(13).ScanFrom(T_world_cur_, 40.0, rng, 0.7, 0.02);
  const EvidenceResult e = ComputeEvidence(*region_, other, T_match_cur_true_, params_);
  ASSERT_TRUE(e.applied);
  EXPECT_LT(e.log_likelihood_ratio, -0.1);
}

TEST_F(EvidenceRegionTest, StructureWhereTheOldMapIsEmptyCountsAgainst) {
  // The current scan has a wall the old map (seen from the match origin) does not: inside the footprint it
  // is evidence against, outside it says nothing.
  std::vector<Eigen::Vector3f> wall;
  for (float y = -5.0f; y <= 5.0f; y += 0.2f) {
    for (float z = -1.5f; z <= 2.0f; z += 0.2f) wall.emplace_back(0.0f, y, z);
  }
  const Eigen::Isometry3d T_match_cur =
      Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 60.0));  // in the sky
  HypothesisParams params = params_;
  params.evidence_region_radius_m = 100.0;
  const EvidenceResult inside = ComputeEvidence(*region_, wall, T_match_cur, params);
  ASSERT_TRUE(inside.applied);
  EXPECT_EQ(inside.num_inliers, 0);
  EXPECT_NEAR(inside.log_likelihood_ratio,
              params.evidence_weight * PointLogLikelihoodRatio(params.evidence_outlier_range_m, params), 1e-9);
  params.evidence_footprint_m = 0.0;
  const Eigen::Isometry3d T_aside = Eigen::Isometry3d(Eigen::Translation3d(30.0, 30.0, 60.0));
  EXPECT_FALSE(ComputeEvidence(*region_, wall, T_aside, params).applied);
}

TEST(EvidenceTest, PaperModelIsTheLiteralGaussianAgainstAUniformNull) {
  HypothesisParams params;
  params.evidence_model = EvidenceModel::kPaper;
  const double sigma = params.evidence_sigma_m, range = params.evidence_outlier_range_m;
  const double at_zero = std::log(std::sqrt(2.0 / std::numbers::pi) / sigma * range);
  EXPECT_NEAR(PointLogLikelihoodRatio(0.0, params), at_zero, 1e-12);
  EXPECT_NEAR(PointLogLikelihoodRatio(range, params), at_zero - 0.5 * (range / sigma) * (range / sigma), 1e-9);
  // Residuals beyond the outlier range count as the range.
  EXPECT_EQ(PointLogLikelihoodRatio(3.0 * range, params), PointLogLikelihoodRatio(range, params));
}

TEST_F(EvidenceRegionTest, FarFromTheRegionGivesNoEvidence) {
  Eigen::Isometry3d far = T_match_cur_true_;
  far.translation() += Eigen::Vector3d(params_.evidence_region_radius_m + 5.0, 0.0, 0.0);
  const EvidenceResult e = ComputeEvidence(*region_, points_cur_, far, params_);
  EXPECT_FALSE(e.applied);
  EXPECT_EQ(e.log_likelihood_ratio, 0.0);
}

TEST_F(EvidenceRegionTest, EvidenceWeightScalesTheLogRatio) {
  HypothesisParams doubled = params_;
  doubled.evidence_weight = 2.0 * params_.evidence_weight;
  const double base = ComputeEvidence(*region_, points_cur_, T_match_cur_true_, params_).log_likelihood_ratio;
  EXPECT_NEAR(ComputeEvidence(*region_, points_cur_, T_match_cur_true_, doubled).log_likelihood_ratio,
              2.0 * base, 1e-12);
}

}  // namespace
}  // namespace pgff

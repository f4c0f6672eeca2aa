#include "pgff/loop/hypothesis_manager.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pgff {
namespace {

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

double TotalMass(const HypothesisManager& m) {
  double total = m.NullPosterior();
  for (int id : m.ActiveIds()) total += m.Posterior(id);
  return total;
}

TEST(HypothesisManagerTest, NewHypothesisTakesItsPriorFromTheOthers) {
  HypothesisManager m{HypothesisParams{}};
  m.Add(1, 0, 10, 2, kIdentity, 0.3);
  EXPECT_NEAR(m.Posterior(1), 0.3, 1e-12);
  EXPECT_NEAR(m.NullPosterior(), 0.7, 1e-12);
  m.Add(2, 0, 10, 5, kIdentity, 0.2);
  EXPECT_NEAR(m.Posterior(2), 0.2, 1e-12);
  EXPECT_NEAR(m.Posterior(1), 0.3 * 0.8, 1e-12);
  EXPECT_NEAR(m.NullPosterior(), 0.7 * 0.8, 1e-12);
  EXPECT_NEAR(TotalMass(m), 1.0, 1e-12);
}

TEST(HypothesisManagerTest, EqualLikelihoodsLeavePosteriorsUnchanged) {
  HypothesisManager m{HypothesisParams{}};
  m.Add(1, 0, 10, 2, kIdentity, 0.3);
  m.Add(2, 0, 10, 5, kIdentity, 0.2);
  m.Add(3, 0, 11, 7, kIdentity, 0.1);
  const double p1 = m.Posterior(1), p2 = m.Posterior(2), p3 = m.Posterior(3), p0 = m.NullPosterior();
  for (int frame = 1; frame <= 20; ++frame) {
    const auto d = m.Update(frame, {{1, -3.7}, {2, -3.7}, {3, -3.7}}, -3.7);
    EXPECT_TRUE(d.committed.empty() && d.rejected.empty() && d.expired.empty());
  }
  EXPECT_NEAR(m.Posterior(1), p1, 1e-12);
  EXPECT_NEAR(m.Posterior(2), p2, 1e-12);
  EXPECT_NEAR(m.Posterior(3), p3, 1e-12);
  EXPECT_NEAR(m.NullPosterior(), p0, 1e-12);
  EXPECT_EQ(m.Get(1).history.size(), 21u);
}

TEST(HypothesisManagerTest, BayesUpdateFollowsEq22) {
  HypothesisManager m{HypothesisParams{}};
  m.Add(1, 0, 10, 2, kIdentity, 0.4);
  m.Update(1, {{1, std::log(3.0)}}, 0.0);
  // P(h1) = 3 * 0.4 / (3 * 0.4 + 1 * 0.6).
  EXPECT_NEAR(m.Posterior(1), 1.2 / 1.8, 1e-12);
  EXPECT_NEAR(m.NullPosterior(), 0.6 / 1.8, 1e-12);
  ASSERT_EQ(m.Get(1).history.size(), 2u);
  EXPECT_NEAR(m.Get(1).history.back().log_likelihood_ratio, std::log(3.0), 1e-12);
}

TEST(HypothesisManagerTest, ConsistentEvidenceCommitsTheCorrectAndRejectsTheWrong) {
  HypothesisParams params;
  HypothesisManager m{params};
  m.Add(1, 0, 10, 2, kIdentity, 0.25);  // correct
  m.Add(2, 0, 10, 6, kIdentity, 0.25);  // alias
  int commit_frame = -1;
  for (int frame = 1; frame <= 60 && commit_frame < 0; ++frame) {
    const auto d = m.Update(frame, {{1, 0.4}, {2, -0.4}}, 0.0);
    if (!d.committed.empty()) {
      EXPECT_EQ(d.committed, std::vector<int>{1});
      commit_frame = frame;
    }
  }
  ASSERT_GT(commit_frame, 0);
  EXPECT_EQ(m.Get(1).status, HypothesisStatus::kCommitted);
  EXPECT_EQ(m.Get(2).status, HypothesisStatus::kRejected);
  EXPECT_LT(m.Get(2).resolved_frame, commit_frame);
  // Start: h1 0.1875 (diluted by h2), h2 0.25, h0 0.5625. h2 falls below tau_reject at t = 6 and its mass
  // returns to h0; then P(h1) / P(h0) grows by e^0.4 per frame and first exceeds 50 at t = 13.
  EXPECT_EQ(m.Get(2).resolved_frame, 6);
  EXPECT_EQ(commit_frame, 13);
  const double last = m.Get(1).history.back().posterior;
  EXPECT_GT(last / (1.0 - last), params.tau_commit);
  EXPECT_NE(m.Get(1).reason.find("tau_commit"), std::string::npos);
  EXPECT_NE(m.Get(2).reason.find("tau_reject"), std::string::npos);
  EXPECT_TRUE(m.ActiveIds().empty());
  EXPECT_NEAR(m.NullPosterior(), 1.0, 1e-12);
}

TEST(HypothesisManagerTest, NullWinsWhenAllCandidatesArePoor) {
  HypothesisManager m{HypothesisParams{}};
  m.Add(1, 0, 10, 2, kIdentity, 0.3);
  m.Add(2, 0, 10, 6, kIdentity, 0.3);
  for (int frame = 1; frame <= 30; ++frame) m.Update(frame, {{1, -0.3}, {2, -0.5}}, 0.0);
  EXPECT_EQ(m.Get(1).status, HypothesisStatus::kRejected);
  EXPECT_EQ(m.Get(2).status, HypothesisStatus::kRejected);
  EXPECT_NEAR(m.NullPosterior(), 1.0, 1e-12);
}

TEST(HypothesisManagerTest, TwoEquallySupportedRivalsDoNotCommit) {
  HypothesisManager m{HypothesisParams{}};
  m.Add(1, 0, 10, 2, kIdentity, 0.3);
  m.Add(2, 0, 10, 6, kIdentity, 0.3);
  for (int frame = 1; frame <= 50; ++frame) m.Update(frame, {{1, 0.5}, {2, 0.5}}, 0.0);
  EXPECT_EQ(m.Get(1).status, HypothesisStatus::kPending);
  EXPECT_EQ(m.Get(2).status, HypothesisStatus::kPending);
  // Their ratio stays at the prior ratio (h1 was diluted by h2's arrival): 0.21 / 0.3.
  EXPECT_NEAR(m.Posterior(1) / m.Posterior(2), 0.7, 1e-9);
}

TEST(HypothesisManagerTest, HMaxPrunesTheLowest) {
  HypothesisParams params;
  params.h_max = 3;
  HypothesisManager m{params};
  m.Add(1, 0, 10, 2, kIdentity, 0.2);
  m.Add(2, 0, 10, 3, kIdentity, 0.06);
  m.Add(3, 0, 10, 4, kIdentity, 0.2);
  m.Add(4, 0, 10, 5, kIdentity, 0.2);
  EXPECT_EQ(m.ActiveIds(), (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(m.Get(2).status, HypothesisStatus::kPruned);
  EXPECT_NE(m.Get(2).reason.find("H_max 3"), std::string::npos);
  EXPECT_NEAR(TotalMass(m), 1.0, 1e-12);
  // A newcomer weaker than every active one is itself pruned.
  m.Add(5, 0, 10, 6, kIdentity, 0.06);
  EXPECT_EQ(m.Get(5).status, HypothesisStatus::kPruned);
}

TEST(HypothesisManagerTest, TMaxExpiresUndecidedHypotheses) {
  HypothesisParams params;
  params.t_max_frames = 10;
  HypothesisManager m{params};
  m.Add(1, 5, 10, 2, kIdentity, 0.3);
  for (int frame = 6; frame <= 15; ++frame) {
    m.Update(frame, {}, 0.0);
    ASSERT_EQ(m.Get(1).status, HypothesisStatus::kPending) << frame;
  }
  const auto d = m.Update(16, {}, 0.0);
  EXPECT_EQ(d.expired, std::vector<int>{1});
  EXPECT_EQ(m.Get(1).status, HypothesisStatus::kExpired);
  EXPECT_EQ(m.Get(1).resolved_frame, 16);
  EXPECT_NE(m.Get(1).reason.find("T_max 10"), std::string::npos);
}

TEST(HypothesisManagerTest, ImmediateModeCommitsAtCreation) {
  HypothesisParams params;
  params.mode = LoopMode::kImmediate;
  HypothesisManager m{params};
  const Hypothesis& h = m.Add(1, 7, 10, 2, kIdentity, 0.1);
  EXPECT_EQ(h.status, HypothesisStatus::kCommitted);
  EXPECT_EQ(h.resolved_frame, 7);
  EXPECT_TRUE(m.ActiveIds().empty());
  EXPECT_NEAR(m.NullPosterior(), 1.0, 1e-12);
}

TEST(HypothesisManagerTest, OffModeNeverCommits) {
  HypothesisParams params;
  params.mode = LoopMode::kOff;
  HypothesisManager m{params};
  EXPECT_EQ(m.Add(1, 7, 10, 2, kIdentity, 0.9 - 1e-9).status, HypothesisStatus::kRejected);
  EXPECT_TRUE(m.ActiveIds().empty());
}

TEST(HypothesisManagerTest, PriorComesFromSimilarityAndFitness) {
  const HypothesisParams params;
  EXPECT_NEAR(HypothesisPrior(0.8, 0.6, params), 0.5 * 0.8 * 0.6, 1e-12);
  EXPECT_NEAR(HypothesisPrior(0.7, 0.1, params), params.prior_min, 1e-12);
}

TEST(HypothesisManagerTest, YoungHypothesesAreNotUpdatedInTheirCreationFrame) {
  HypothesisManager m{HypothesisParams{}};
  m.Add(1, 4, 10, 2, kIdentity, 0.3);
  m.Update(4, {{1, 5.0}}, 0.0);
  EXPECT_NEAR(m.Posterior(1), 0.3, 1e-12);
  EXPECT_EQ(m.Get(1).history.size(), 1u);
}

}  // namespace
}  // namespace pgff

// RefineAcceptedLoops (issue 24): an accepted inter-session loop registered again, submap of the query
// session against submap of the match session. On the campus the verified loops (one scan against a
// submap) were 0.12-0.16 deg off in roll and pitch; here each keyframe scan carries its own random tilt
// (an attitude error of that size), which a one-scan registration inherits and the submap-to-submap
// refinement averages over the submap's keyframes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "../loop/synthetic_scene.h"
#include "pgff/lie/so3.h"
#include "pgff/loop/verification.h"
#include "pgff/merge/cross_session.h"

namespace pgff::merge {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kKeyframes = 11;
constexpr double kScanTiltSigmaDeg = 0.15;

// A session driving the corridor y = y_m of the box world, a keyframe every 4 m, scans taken from the true
// poses and then tilted by their own random roll and pitch; the session's poses are the true ones.
MergeSession CorridorSession(const loop_test::Scene& scene, double x0_m, double y_m, double yaw_rad,
                             std::uint64_t seed) {
  MergeSession s;
  Rng rng(seed);
  for (int k = 0; k < kKeyframes; ++k) {
    const Eigen::Isometry3d T_world_body = loop_test::PlanarPose(x0_m + 4.0 * k, y_m, yaw_rad);
    s.trajectory.poses.push_back(T_world_body);
    s.trajectory.stamps_ns.push_back(TimeNs{k} * 100'000'000);
    s.keyframe_pose_index.push_back(static_cast<std::size_t>(k));
    const Eigen::Matrix3f R_tilt =
        lie::ExpSO3(Eigen::Vector3d(rng.Gaussian(0.0, kScanTiltSigmaDeg * kDeg),
                                    rng.Gaussian(0.0, kScanTiltSigmaDeg * kDeg), 0.0))
            .cast<float>();
    KeyframeScan scan;
    for (const Eigen::Vector3f& p : scene.ScanFrom(T_world_body, 40.0, rng, 0.5, 0.02)) {
      const Eigen::Vector3f q = R_tilt * p;
      scan.x.push_back(q.x());
      scan.y.push_back(q.y());
      scan.z.push_back(q.z());
    }
    s.scans.push_back(std::move(scan));
  }
  return s;
}

struct PoseError {
  double deg = 0.0, m = 0.0;
};

PoseError ErrorOf(const Eigen::Isometry3d& T, const Eigen::Isometry3d& T_true) {
  const Eigen::Isometry3d E = T_true.inverse() * T;
  return {loop_test::AngleDeg(E.rotation()), E.translation().norm()};
}

class LoopRefinement : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = loop_test::BoxWorld(11);
    a_ = CorridorSession(scene_, -20.0, 0.0, 0.0, 21);
    b_ = CorridorSession(scene_, -19.5, 1.0, 3.0 * kDeg, 22);
    T_a_b_true_ = a_.KeyframePose(kMiddle).inverse() * b_.KeyframePose(kMiddle);
  }
  static constexpr int kMiddle = kKeyframes / 2;
  loop_test::Scene scene_;
  MergeSession a_, b_;
  Eigen::Isometry3d T_a_b_true_;
  LoopCloserParams loop_;
};

TEST_F(LoopRefinement, SubmapToSubmapAveragesTheTiltOfSingleScans) {
  const MergeParams params;
  const LoopVerificationParams refinement = RefinementRegistration(loop_.verification, params);
  SessionIndex a(a_, loop_, refinement), b(b_, loop_, refinement);
  std::vector<InterSessionLoop> loops;
  std::vector<Eigen::Isometry3d> T_a_b_true;
  double verified_sq_deg = 0.0;
  for (int k : {3, 5, 7}) {
    T_a_b_true.push_back(a_.KeyframePose(k).inverse() * b_.KeyframePose(k));
    // As FindInterSessionLoops: the query scan against the match submap, from a guess 0.3 deg and 3 cm off.
    const Eigen::Isometry3d guess = T_a_b_true.back() * Eigen::Translation3d(0.03, 0.0, 0.0) *
                                    Eigen::AngleAxisd(0.3 * kDeg, Eigen::Vector3d::UnitX());
    const VerificationResult v = VerifyPrepared(b.QueryCloud(k), a.SubmapCloud(k), guess, loop_.verification);
    ASSERT_TRUE(v.passed) << k << ": " << v.reason;
    verified_sq_deg += std::pow(ErrorOf(v.T_match_query, T_a_b_true.back()).deg, 2);
    InterSessionLoop l;
    l.keyframe_a = l.keyframe_b = k;
    l.T_a_b = v.T_match_query;
    l.accepted = true;
    loops.push_back(l);
  }
  ASSERT_EQ(RefineAcceptedLoops(a, b, loops, loop_.verification, params), 3);
  double refined_sq_deg = 0.0, refined_sq_m = 0.0;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const PoseError e = ErrorOf(loops[i].T_a_b, T_a_b_true[i]);
    refined_sq_deg += e.deg * e.deg;
    refined_sq_m += e.m * e.m;
    // The alignment the loop implies follows its refined transform.
    const int k = loops[i].keyframe_a;
    EXPECT_TRUE(loops[i].T_worldA_worldB.isApprox(
        a_.KeyframePose(k) * loops[i].T_a_b * b_.KeyframePose(k).inverse(), 1e-9));
  }
  const double verified_rms_deg = std::sqrt(verified_sq_deg / 3.0),
               refined_rms_deg = std::sqrt(refined_sq_deg / 3.0);
  const double refined_rms_m = std::sqrt(refined_sq_m / 3.0);
  std::printf("rotation rms: verified %.4f deg, refined %.4f deg; refined translation rms %.4f m\n",
              verified_rms_deg, refined_rms_deg, refined_rms_m);
  // One tilted scan against 11 (relative tilt ~ sigma sqrt(1 + 1/11) per axis) becomes 11 against 11
  // (sigma sqrt(2/11)): about 0.43 times.
  EXPECT_LT(refined_rms_deg, 0.6 * verified_rms_deg);
  EXPECT_LT(refined_rms_deg, 0.1);
  // The translation is not the refinement's gain: a neighbour's tilt lifts its ground under the loop's
  // keyframe by its distance times the tilt (0.15 deg x 4-20 m = 1-5 cm), which the submap averages.
  EXPECT_LT(refined_rms_m, 0.02);
}

TEST_F(LoopRefinement, NoRefinementAtVoxelZeroAndNoneOfLoopsNotAccepted) {
  MergeParams params;
  SessionIndex a(a_, loop_, RefinementRegistration(loop_.verification, params)),
      b(b_, loop_, RefinementRegistration(loop_.verification, params));
  const Eigen::Isometry3d guess = T_a_b_true_ * Eigen::AngleAxisd(0.3 * kDeg, Eigen::Vector3d::UnitX());
  std::vector<InterSessionLoop> loops(2);
  for (InterSessionLoop& l : loops) {
    l.keyframe_a = l.keyframe_b = kMiddle;
    l.T_a_b = guess;
  }
  loops[0].accepted = true;
  EXPECT_EQ(RefineAcceptedLoops(a, b, loops, loop_.verification, params), 1);
  EXPECT_TRUE(loops[1].T_a_b.isApprox(guess, 0.0));  // not accepted: untouched
  loops[0].T_a_b = guess;
  params.refine_voxel_m = 0.0;
  EXPECT_EQ(RefineAcceptedLoops(a, b, loops, loop_.verification, params), 0);
  EXPECT_TRUE(loops[0].T_a_b.isApprox(guess, 0.0));
  EXPECT_EQ(a.RefinementCloudsPrepared() + b.RefinementCloudsPrepared(), 2);  // one per session, cached
}

TEST(MergeParams, BadRefinementValuesAreNamed) {
  MergeParams bad;
  bad.refine_voxel_m = -0.1;
  bad.refine_submap_radius_keyframes = -1;
  bad.refine_correspondence_m = 0.0;
  const ValidationErrors e = bad.Validate();
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NE(e[0].find("refine_voxel_m"), std::string::npos) << e[0];
  EXPECT_NE(e[1].find("refine_submap_radius_keyframes"), std::string::npos) << e[1];
  EXPECT_NE(e[2].find("refine_correspondence_m"), std::string::npos) << e[2];
}

}  // namespace
}  // namespace pgff::merge

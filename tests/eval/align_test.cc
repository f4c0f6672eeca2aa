#include "pgff/eval/align.h"

#include <gtest/gtest.h>

#include "eval_test_util.h"
#include "pgff/common/rng.h"

namespace pgff::eval {
namespace {

// Exact data: the recovered transform differs from the true one by rounding only.
constexpr double kExact = 1e-10;

Sim3Transform KnownSim3() {
  Sim3Transform T;
  T.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  T.translation = Eigen::Vector3d(3.0, -1.5, 12.0);
  T.scale = 2.5;
  return T;
}

std::vector<Eigen::Vector3d> RandomPoints(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < n; ++i)
    points.emplace_back(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(-3, 3));
  return points;
}

TEST(Umeyama, RecoversKnownSim3Exactly) {
  const Sim3Transform truth = KnownSim3();
  const std::vector<Eigen::Vector3d> source = RandomPoints(50, 7);
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(truth * p);
  const auto found = Umeyama(source, target, /*with_scale=*/true);
  ASSERT_TRUE(found.has_value());
  EXPECT_NEAR(found->scale, truth.scale, kExact);
  EXPECT_LT((found->rotation - truth.rotation).norm(), kExact);
  EXPECT_LT((found->translation - truth.translation).norm(), kExact);
}

TEST(Umeyama, Se3AlignmentKeepsUnitScaleAndRecoversRigidMotion) {
  Sim3Transform truth = KnownSim3();
  truth.scale = 1.0;
  const std::vector<Eigen::Vector3d> source = RandomPoints(20, 11);
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(truth * p);
  const auto found = Umeyama(source, target, /*with_scale=*/false);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->scale, 1.0);
  EXPECT_LT((found->rotation - truth.rotation).norm(), kExact);
  EXPECT_LT((found->translation - truth.translation).norm(), kExact);
}

TEST(Umeyama, RotationIsProperEvenForMirroredPoints) {
  // A reflection is the best orthogonal fit of mirrored points; Umeyama's S (eq 39) keeps det R = +1.
  const std::vector<Eigen::Vector3d> source = RandomPoints(30, 3);
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.emplace_back(p.x(), p.y(), -p.z());
  const auto found = Umeyama(source, target, true);
  ASSERT_TRUE(found.has_value());
  EXPECT_NEAR(found->rotation.determinant(), 1.0, kExact);
}

TEST(Umeyama, DegenerateInputsHaveNoAlignment) {
  const std::vector<Eigen::Vector3d> one = {Eigen::Vector3d(1, 2, 3)};
  EXPECT_FALSE(Umeyama(one, one, false).has_value());
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(Umeyama(same, same, true).has_value());
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 5; ++i) line.emplace_back(i, 2.0 * i, 0.0);
  EXPECT_FALSE(Umeyama(line, line, false).has_value());
  EXPECT_FALSE(Umeyama(RandomPoints(4, 1), RandomPoints(5, 1), false).has_value());
}

TEST(Alignment, TransformedTrajectoryLandsOnReference) {
  const Trajectory ref = synthetic::Helix(200);
  const Sim3Transform truth = KnownSim3();
  Sim3Transform inverse;  // est = truth^-1 * ref, so aligning est gives ref back
  inverse.rotation = truth.rotation.transpose();
  inverse.scale = 1.0 / truth.scale;
  inverse.translation = -inverse.scale * (inverse.rotation * truth.translation);
  const Trajectory est = Transformed(ref, inverse);
  const auto found = ComputeAlignment(ref, est, Alignment::kSim3);
  ASSERT_TRUE(found.has_value());
  const Trajectory aligned = Transformed(est, *found);
  for (std::size_t i = 0; i < ref.Size(); ++i) {
    EXPECT_LT((aligned.poses[i].matrix() - ref.poses[i].matrix()).norm(), 1e-9) << "pose " << i;
  }
  EXPECT_EQ(aligned.stamps_ns, ref.stamps_ns);
}

TEST(Alignment, NamesParseBack) {
  for (const Alignment a : {Alignment::kNone, Alignment::kSe3, Alignment::kSim3}) {
    EXPECT_EQ(ParseAlignment(AlignmentName(a)), a);
  }
  EXPECT_FALSE(ParseAlignment("7dof").has_value());
}

}  // namespace
}  // namespace pgff::eval

// Property tests for SE(3) with the [rho; phi] (translation first) tangent layout: round trips, the
// matrix exponential as an oracle, adjoint identities, and Jacobians against central differences.
#include "pgff/lie/se3.h"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "lie_test_util.h"

namespace pgff::lie {
namespace {

using test::AllNear;
using test::kNumericTol;
using test::kPi;
using test::kRoundTripTol;
using test::NumericJacobian;
using test::RandomPose;
using test::RandomTwist;
using test::RandomUnitVector;

const Matrix6d kI6 = Matrix6d::Identity();

// Translations here are up to 10 m, so absolute errors scale by ~10 against the unit-scale kRoundTripTol.
constexpr double kPoseTol = 10 * kRoundTripTol;
// As for SO(3): O(eps) with the symmetric-part log, O(eps / sin(theta)) without (see so3_test.cc).
constexpr double kNearPiTol = 1e-9;

Vector6d Twist(const Eigen::Vector3d& rho, const Eigen::Vector3d& phi) {
  Vector6d xi;
  xi << rho, phi;
  return xi;
}

/// Twists whose rotation angles exercise the SO(3) series (1e-3), the Q series (0.1) and near pi.
std::vector<Vector6d> SampleTwists(Rng& rng) {
  std::vector<Vector6d> out = {Vector6d::Zero(),
                               Twist(Eigen::Vector3d(1.0, -2.0, 0.5), Eigen::Vector3d::Zero())};
  for (double angle : {1e-9, 1e-6, 1e-3, 0.05, 0.1 * (1 - 1e-9), 0.1 * (1 + 1e-9), 1.0, 2.5, kPi - 1e-6}) {
    out.push_back(Twist(rng.Uniform(0.1, 3.0) * RandomUnitVector(rng), angle * RandomUnitVector(rng)));
  }
  for (int i = 0; i < 50; ++i) out.push_back(RandomTwist(rng, 3.0, kPi));
  return out;
}

Eigen::Matrix4d Matrix(const Eigen::Isometry3d& T) {
  return T.matrix();
}

TEST(Se3, HatActsOnHomogeneousPointsAndVeeInvertsIt) {
  Rng rng(21);
  for (int i = 0; i < 100; ++i) {
    const Vector6d xi = RandomTwist(rng, 5.0, kPi);
    const Eigen::Vector3d p = rng.GaussianVector(3);
    const Eigen::Vector4d moved = HatSE3(xi) * p.homogeneous();
    EXPECT_TRUE(AllNear(moved.head<3>(), xi.tail<3>().cross(p) + xi.head<3>(), kRoundTripTol));
    EXPECT_EQ(moved.w(), 0.0);
    EXPECT_TRUE(AllNear(VeeSE3(HatSE3(xi)), xi, 0.0));
  }
}

TEST(Se3, ExpMatchesMatrixExponentialOfTwist) {
  Rng rng(22);
  for (const Vector6d& xi : SampleTwists(rng)) {
    const Eigen::Matrix4d oracle = HatSE3(xi).exp();
    EXPECT_TRUE(AllNear(Matrix(ExpSE3(xi)), oracle, kPoseTol)) << xi.transpose();
  }
}

TEST(Se3, ExpOfPureRotationAndPureTranslation) {
  Rng rng(23);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d v = 2.0 * RandomUnitVector(rng);
    const Eigen::Isometry3d T_rot = ExpSE3(Twist(Eigen::Vector3d::Zero(), v));
    EXPECT_TRUE(AllNear(T_rot.linear(), ExpSO3(v), 0.0));
    EXPECT_TRUE(AllNear(T_rot.translation(), Eigen::Vector3d::Zero(), 0.0));
    const Eigen::Isometry3d T_trans = ExpSE3(Twist(v, Eigen::Vector3d::Zero()));
    EXPECT_TRUE(AllNear(T_trans.linear(), Eigen::Matrix3d::Identity(), 0.0));
    EXPECT_TRUE(AllNear(T_trans.translation(), v, 0.0));
  }
}

TEST(Se3, LogInvertsExp) {
  Rng rng(24);
  for (const Vector6d& xi : SampleTwists(rng)) {
    const double tol = xi.tail<3>().norm() > kPi - 1e-3 ? kNearPiTol : kPoseTol;
    EXPECT_TRUE(AllNear(LogSE3(ExpSE3(xi)), xi, tol)) << xi.transpose();
  }
  for (double delta : {1e-3, 1e-6, 1e-9}) {
    for (int i = 0; i < 20; ++i) {
      const Vector6d xi = Twist(3.0 * RandomUnitVector(rng), (kPi - delta) * RandomUnitVector(rng));
      EXPECT_TRUE(AllNear(LogSE3(ExpSE3(xi)), xi, kNearPiTol)) << "pi - " << delta;
    }
  }
}

TEST(Se3, ExpInvertsLogOnRandomPosesAndHalfTurns) {
  Rng rng(25);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 500; ++i) poses.push_back(RandomPose(rng, 10.0));
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d a = RandomUnitVector(rng);
    Eigen::Isometry3d T = RandomPose(rng, 10.0);
    T.linear() = 2.0 * a * a.transpose() - Eigen::Matrix3d::Identity();  // exactly pi about a
    poses.push_back(T);
  }
  for (const Eigen::Isometry3d& T : poses) {
    const Vector6d xi = LogSE3(T);
    EXPECT_LE(xi.tail<3>().norm(), kPi + 1e-15);
    EXPECT_TRUE(AllNear(Matrix(ExpSE3(xi)), Matrix(T), kPoseTol));
  }
}

TEST(Se3, InverseIsExpOfMinusTwist) {
  Rng rng(26);
  for (int i = 0; i < 200; ++i) {
    const Vector6d xi = RandomTwist(rng, 5.0, kPi - 1e-3);
    const Eigen::Isometry3d T = ExpSE3(xi);
    EXPECT_TRUE(AllNear(Matrix(ExpSE3(-xi)), Matrix(T.inverse()), kPoseTol));
    EXPECT_TRUE(AllNear(LogSE3(T.inverse()), -LogSE3(T), kPoseTol));
  }
}

TEST(Se3, AdjointConjugatesExp) {
  Rng rng(27);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d T = RandomPose(rng, 5.0);
    const Vector6d xi = RandomTwist(rng, 2.0, kPi);
    EXPECT_TRUE(AllNear(Matrix(ExpSE3(Adjoint(T) * xi)), Matrix(T * ExpSE3(xi) * T.inverse()), kPoseTol));
  }
}

TEST(Se3, AdjointIsAGroupHomomorphism) {
  Rng rng(28);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d T1 = RandomPose(rng, 5.0), T2 = RandomPose(rng, 5.0);
    EXPECT_TRUE(AllNear(Adjoint(T1 * T2), Adjoint(T1) * Adjoint(T2), kPoseTol));
    EXPECT_TRUE(AllNear(Adjoint(T1.inverse()), Adjoint(T1).inverse(), kPoseTol));
  }
}

TEST(Se3, LeftJacobianMatchesNumericDifference) {
  Rng rng(29);
  for (const Vector6d& xi : SampleTwists(rng)) {
    const Eigen::Isometry3d T_inv = ExpSE3(xi).inverse();
    // Exp(xi + d) = Exp(Jl d) Exp(xi)  =>  Log(Exp(xi + d) Exp(xi)^-1) ~= Jl d.
    const auto f = [&](const Vector6d& d) { return LogSE3(ExpSE3(xi + d) * T_inv); };
    EXPECT_TRUE(AllNear(LeftJacobianSE3(xi), NumericJacobian<6>(f), kNumericTol)) << xi.transpose();
  }
}

TEST(Se3, RightJacobianMatchesNumericDifference) {
  Rng rng(30);
  for (const Vector6d& xi : SampleTwists(rng)) {
    const Eigen::Isometry3d T_inv = ExpSE3(xi).inverse();
    const auto f = [&](const Vector6d& d) { return LogSE3(T_inv * ExpSE3(xi + d)); };
    EXPECT_TRUE(AllNear(RightJacobianSE3(xi), NumericJacobian<6>(f), kNumericTol)) << xi.transpose();
  }
}

TEST(Se3, InverseJacobiansMatchNumericDifferenceOfLog) {
  // Log(Exp(xi) Exp(d)) ~= xi + Jr^-1 d; rotation kept below pi - 0.1 so the log never wraps.
  Rng rng(31);
  for (const Vector6d& xi : SampleTwists(rng)) {
    if (xi.tail<3>().norm() > kPi - 0.1) continue;
    const Eigen::Isometry3d T = ExpSE3(xi);
    const auto right = [&](const Vector6d& d) { return LogSE3(T * ExpSE3(d)); };
    const auto left = [&](const Vector6d& d) { return LogSE3(ExpSE3(d) * T); };
    EXPECT_TRUE(AllNear(RightJacobianInverseSE3(xi), NumericJacobian<6>(right), kNumericTol));
    EXPECT_TRUE(AllNear(LeftJacobianInverseSE3(xi), NumericJacobian<6>(left), kNumericTol));
  }
}

TEST(Se3, JacobianTimesInverseIsIdentity) {
  Rng rng(32);
  for (const Vector6d& xi : SampleTwists(rng)) {
    EXPECT_TRUE(AllNear(LeftJacobianSE3(xi) * LeftJacobianInverseSE3(xi), kI6, kPoseTol));
    EXPECT_TRUE(AllNear(RightJacobianSE3(xi) * RightJacobianInverseSE3(xi), kI6, kPoseTol));
  }
}

TEST(Se3, LeftJacobianIsAdjointTimesRightJacobian) {
  Rng rng(33);
  for (const Vector6d& xi : SampleTwists(rng)) {
    EXPECT_TRUE(AllNear(LeftJacobianSE3(xi), Adjoint(ExpSE3(xi)) * RightJacobianSE3(xi), kPoseTol));
  }
}

TEST(Se3, QIsContinuousAcrossItsSeriesThreshold) {
  // The Q series and closed form must agree where they meet (theta = 0.1). The closed form's cancellation
  // costs ~eps / theta * |rho| ~ 1e-14 there and Q itself moves by |dQ/dtheta| * 2e-15 ~ 1e-15 across the
  // gap, while a wrong series coefficient (even of theta^6) jumps by >= 1e-12.
  Rng rng(34);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d rho = 3.0 * RandomUnitVector(rng), axis = RandomUnitVector(rng);
    const Eigen::Matrix3d below = LeftJacobianQSE3(Twist(rho, 0.1 * (1 - 1e-14) * axis));
    const Eigen::Matrix3d above = LeftJacobianQSE3(Twist(rho, 0.1 * (1 + 1e-14) * axis));
    EXPECT_TRUE(AllNear(below, above, 5e-14));
  }
}

TEST(Se3, BoxplusIsRightPerturbationAndBoxminusInvertsIt) {
  Rng rng(35);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d T1 = RandomPose(rng, 10.0), T2 = RandomPose(rng, 10.0);
    const Vector6d delta = RandomTwist(rng, 2.0, kPi - 1e-3);
    EXPECT_TRUE(AllNear(Matrix(BoxplusSE3(T1, delta)), Matrix(T1 * ExpSE3(delta)), 0.0));
    EXPECT_TRUE(AllNear(BoxminusSE3(BoxplusSE3(T1, delta), T1), delta, kPoseTol));
    EXPECT_TRUE(AllNear(Matrix(BoxplusSE3(T2, BoxminusSE3(T1, T2))), Matrix(T1), kPoseTol));
    // A pure body-frame translation moves the origin by R1 rho in the world frame.
    const Eigen::Vector3d rho = delta.head<3>();
    EXPECT_TRUE(AllNear(BoxplusSE3(T1, Twist(rho, Eigen::Vector3d::Zero())).translation(),
                        T1.translation() + T1.linear() * rho, kPoseTol));
  }
}

TEST(Se3, ExtrinsicFromDegreesIsYawThenTranslation) {
  // yaw 90 deg (roll, pitch 0): x -> y; the translation is applied after the rotation.
  const Eigen::Isometry3d T =
      PoseFromTranslationRollPitchYawDeg(Eigen::Vector3d(1.0, 2.0, 3.0), Eigen::Vector3d(0.0, 0.0, 90.0));
  EXPECT_TRUE(AllNear(T * Eigen::Vector3d::UnitX(), Eigen::Vector3d(1.0, 3.0, 3.0), 1e-15));
  // Degrees, not radians: 30/20/10 deg equals RotationFromRollPitchYaw of the same angles in radians.
  const Eigen::Isometry3d U = PoseFromTranslationRollPitchYawDeg(Eigen::Vector3d::Zero(),
                                                                 Eigen::Vector3d(30.0, 20.0, 10.0));
  EXPECT_TRUE(AllNear(U.linear(), RotationFromRollPitchYaw(kPi / 6, kPi / 9, kPi / 18), 1e-15));
}

}  // namespace
}  // namespace pgff::lie

// Property tests for SO(3) (Sophus/manif style): round trips, edge cases near identity and pi, analytic
// Jacobians against central differences, and independent oracles (Eigen's AngleAxis, half-angle formula).
#include "pgff/lie/so3.h"

#include <gtest/gtest.h>

#include <vector>

#include "lie_test_util.h"

namespace pgff::lie {
namespace {

using test::AllNear;
using test::kNumericTol;
using test::kPi;
using test::kRoundTripTol;
using test::NumericJacobian;
using test::RandomRotation;
using test::RandomRotationVector;
using test::RandomUnitVector;

const Eigen::Matrix3d kI = Eigen::Matrix3d::Identity();

// Near pi, R's entries carry O(eps) rounding, which moves the recovered angle and axis by O(eps) with the
// symmetric-part method but by O(eps / sin(theta)) (~1e-7 at pi - 1e-9) with the antisymmetric part alone.
// 1e-10 sits between the two, so the test tells them apart.
constexpr double kNearPiTol = 1e-10;

/// Angles (rad) that exercise the series branch, its threshold and ordinary values.
std::vector<Eigen::Vector3d> SampleRotationVectors(Rng& rng) {
  std::vector<Eigen::Vector3d> out = {Eigen::Vector3d::Zero()};
  for (double angle : {1e-12, 1e-9, 1e-6, 1e-3 * (1 - 1e-9), 1e-3 * (1 + 1e-9), 0.1, 1.0, 2.5, kPi - 1e-6}) {
    out.push_back(angle * RandomUnitVector(rng));
  }
  for (int i = 0; i < 50; ++i) out.push_back(RandomRotationVector(rng, 0.0, kPi));
  return out;
}

TEST(So3, HatIsSkewSymmetricAndGivesCrossProduct) {
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d a = rng.GaussianVector(3), b = rng.GaussianVector(3);
    EXPECT_TRUE(AllNear(Hat(a).transpose(), -Hat(a), 0.0));
    EXPECT_TRUE(AllNear(Hat(a) * b, a.cross(b), kRoundTripTol));
    EXPECT_TRUE(AllNear(Vee(Hat(a)), a, 0.0));
  }
}

TEST(So3, ExpOfZeroIsIdentity) {
  EXPECT_TRUE(AllNear(ExpSO3(Eigen::Vector3d::Zero()), kI, 0.0));
}

TEST(So3, ExpMatchesAngleAxisAndIsARotation) {
  Rng rng(2);
  for (const Eigen::Vector3d& phi : SampleRotationVectors(rng)) {
    const Eigen::Matrix3d R = ExpSO3(phi);
    const double angle = phi.norm();
    const Eigen::Matrix3d R_oracle =
        angle > 0.0 ? Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix() : kI;
    EXPECT_TRUE(AllNear(R, R_oracle, kRoundTripTol)) << "phi = " << phi.transpose();
    EXPECT_TRUE(AllNear(R.transpose() * R, kI, kRoundTripTol));
    EXPECT_NEAR(R.determinant(), 1.0, kRoundTripTol);
  }
}

TEST(So3, LogInvertsExpOnRandomVectors) {
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d phi = RandomRotationVector(rng, 0.0, kPi - 1e-3);
    EXPECT_TRUE(AllNear(LogSO3(ExpSO3(phi)), phi, kRoundTripTol)) << "phi = " << phi.transpose();
  }
}

TEST(So3, LogInvertsExpNearIdentityToRelativePrecision) {
  // The off-diagonal entries of Exp(phi) keep full relative precision for tiny phi, so an atan2-based log
  // recovers phi relatively; acos(trace) would return 0 below ~1e-8.
  Rng rng(4);
  EXPECT_TRUE(AllNear(LogSO3(kI), Eigen::Vector3d::Zero(), 0.0));
  for (double angle : {1e-15, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3 * (1 - 1e-9), 1e-3 * (1 + 1e-9)}) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d phi = angle * RandomUnitVector(rng);
      EXPECT_TRUE(AllNear(LogSO3(ExpSO3(phi)), phi, 1e-12 * angle)) << "angle = " << angle;
    }
  }
}

TEST(So3, LogInvertsExpNearPi) {
  Rng rng(5);
  for (double delta : {1e-2, 1e-3, 1e-6, 1e-9}) {
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector3d phi = (kPi - delta) * RandomUnitVector(rng);
      EXPECT_TRUE(AllNear(LogSO3(ExpSO3(phi)), phi, kNearPiTol)) << "pi - " << delta;
    }
  }
}

TEST(So3, LogAtExactlyPiIsAnAxisOfEitherSign) {
  Rng rng(6);
  std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                       Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1, -1, 0).normalized()};
  for (int i = 0; i < 50; ++i) axes.push_back(RandomUnitVector(rng));
  for (const Eigen::Vector3d& a : axes) {
    // Both the exact half-turn 2 a a^T - I (zero antisymmetric part) and Exp's rounded version.
    for (const Eigen::Matrix3d& R : {Eigen::Matrix3d(2.0 * a * a.transpose() - kI), ExpSO3(kPi * a)}) {
      const Eigen::Vector3d phi = LogSO3(R);
      EXPECT_NEAR(phi.norm(), kPi, kNearPiTol);
      EXPECT_NEAR(std::abs(phi.normalized().dot(a)), 1.0, kNearPiTol) << "axis " << a.transpose();
      EXPECT_TRUE(AllNear(ExpSO3(phi), R, kRoundTripTol));
    }
  }
}

TEST(So3, ExpInvertsLogOnUniformRotations) {
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d phi = LogSO3(R);
    EXPECT_LE(phi.norm(), kPi + 1e-15);
    EXPECT_TRUE(AllNear(ExpSO3(phi), R, kRoundTripTol));
  }
}

TEST(So3, RightJacobianMatchesNumericDifference) {
  Rng rng(8);
  for (const Eigen::Vector3d& phi : SampleRotationVectors(rng)) {
    const Eigen::Matrix3d R_inv = ExpSO3(phi).transpose();
    // Exp(phi + d) = Exp(phi) Exp(Jr d)  =>  Log(Exp(phi)^T Exp(phi + d)) ~= Jr d.
    const auto f = [&](const Eigen::Vector3d& d) { return LogSO3(R_inv * ExpSO3(phi + d)); };
    EXPECT_TRUE(AllNear(RightJacobianSO3(phi), NumericJacobian<3>(f), kNumericTol)) << phi.transpose();
  }
}

TEST(So3, LeftJacobianMatchesNumericDifference) {
  Rng rng(9);
  for (const Eigen::Vector3d& phi : SampleRotationVectors(rng)) {
    const Eigen::Matrix3d R_inv = ExpSO3(phi).transpose();
    const auto f = [&](const Eigen::Vector3d& d) { return LogSO3(ExpSO3(phi + d) * R_inv); };
    EXPECT_TRUE(AllNear(LeftJacobianSO3(phi), NumericJacobian<3>(f), kNumericTol)) << phi.transpose();
  }
}

TEST(So3, InverseJacobiansMatchNumericDifferenceOfLog) {
  // Log(Exp(phi) Exp(d)) ~= phi + Jr^-1 d. Kept below pi - 0.1 so phi +- h never wraps past pi.
  Rng rng(10);
  for (const Eigen::Vector3d& phi : SampleRotationVectors(rng)) {
    if (phi.norm() > kPi - 0.1) continue;
    const Eigen::Matrix3d R = ExpSO3(phi);
    const auto right = [&](const Eigen::Vector3d& d) { return LogSO3(R * ExpSO3(d)); };
    const auto left = [&](const Eigen::Vector3d& d) { return LogSO3(ExpSO3(d) * R); };
    EXPECT_TRUE(AllNear(RightJacobianInverseSO3(phi), NumericJacobian<3>(right), kNumericTol));
    EXPECT_TRUE(AllNear(LeftJacobianInverseSO3(phi), NumericJacobian<3>(left), kNumericTol));
  }
}

TEST(So3, JacobianTimesInverseIsIdentity) {
  Rng rng(11);
  std::vector<Eigen::Vector3d> samples = SampleRotationVectors(rng);
  samples.push_back((kPi - 1e-9) * RandomUnitVector(rng));
  samples.push_back(kPi * RandomUnitVector(rng));
  for (const Eigen::Vector3d& phi : samples) {
    EXPECT_TRUE(AllNear(RightJacobianSO3(phi) * RightJacobianInverseSO3(phi), kI, kRoundTripTol));
    EXPECT_TRUE(AllNear(LeftJacobianSO3(phi) * LeftJacobianInverseSO3(phi), kI, kRoundTripTol));
  }
}

TEST(So3, LeftJacobianIsRotatedRightJacobian) {
  Rng rng(12);
  for (const Eigen::Vector3d& phi : SampleRotationVectors(rng)) {
    EXPECT_TRUE(AllNear(LeftJacobianSO3(phi), ExpSO3(phi) * RightJacobianSO3(phi), kRoundTripTol));
  }
}

TEST(So3, BoxminusInvertsBoxplus) {
  Rng rng(13);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R1 = RandomRotation(rng), R2 = RandomRotation(rng);
    const Eigen::Vector3d d = RandomRotationVector(rng, 0.0, kPi - 1e-3);
    EXPECT_TRUE(AllNear(BoxminusSO3(BoxplusSO3(R1, d), R1), d, kRoundTripTol));
    EXPECT_TRUE(AllNear(BoxplusSO3(R2, BoxminusSO3(R1, R2)), R1, kRoundTripTol));
    // Right perturbation: the increment acts in the body frame of R1.
    EXPECT_TRUE(AllNear(BoxplusSO3(R1, d), R1 * ExpSO3(d), 0.0));
  }
}

TEST(So3, QuaternionMatchesHalfAngleFormula) {
  Rng rng(14);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d axis = RandomUnitVector(rng);
    const double angle = rng.Uniform(0.0, kPi - 1e-6);
    const Eigen::Quaterniond q = QuaternionFromRotation(ExpSO3(angle * axis));
    EXPECT_NEAR(q.w(), std::cos(0.5 * angle), kRoundTripTol);
    EXPECT_TRUE(AllNear(q.vec(), std::sin(0.5 * angle) * axis, kRoundTripTol));
  }
}

TEST(So3, QuaternionRoundTripsAreCanonical) {
  Rng rng(15);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Quaterniond q = QuaternionFromRotation(R);
    EXPECT_GE(q.w(), 0.0);
    EXPECT_NEAR(q.norm(), 1.0, kRoundTripTol);
    EXPECT_TRUE(AllNear(RotationFromQuaternion(q), R, kRoundTripTol));

    // Any quaternion (either sign, any scale) maps back to its canonical unit representative.
    const Eigen::Quaterniond p(rng.Gaussian(), rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    const Eigen::Vector4d p_canonical = (p.w() < 0 ? -1.0 : 1.0) * p.normalized().coeffs();
    const Eigen::Quaterniond scaled(3.7 * p.coeffs());
    EXPECT_TRUE(
        AllNear(QuaternionFromRotation(RotationFromQuaternion(scaled)).coeffs(), p_canonical, kRoundTripTol));
  }
}

TEST(So3, RollPitchYawIsZyxProductOfAxisRotations) {
  Rng rng(16);
  for (int i = 0; i < 200; ++i) {
    const double roll = rng.Uniform(-kPi, kPi), pitch = rng.Uniform(-kPi / 2, kPi / 2);
    const double yaw = rng.Uniform(-kPi, kPi);
    const Eigen::Matrix3d R_oracle = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
    EXPECT_TRUE(AllNear(RotationFromRollPitchYaw(roll, pitch, yaw), R_oracle, kRoundTripTol));
  }
  // Yaw of +90 deg turns the x axis into the y axis.
  EXPECT_TRUE(AllNear(RotationFromRollPitchYaw(0, 0, kPi / 2) * Eigen::Vector3d::UnitX(),
                      Eigen::Vector3d::UnitY(), kRoundTripTol));
}

TEST(So3, RollPitchYawRoundTrips) {
  Rng rng(17);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d rpy(rng.Uniform(-kPi, kPi), rng.Uniform(-kPi / 2 + 1e-3, kPi / 2 - 1e-3),
                              rng.Uniform(-kPi, kPi));
    EXPECT_TRUE(AllNear(RollPitchYawFromRotation(RotationFromRollPitchYaw(rpy.x(), rpy.y(), rpy.z())), rpy,
                        kRoundTripTol));
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d angles = RollPitchYawFromRotation(R);
    EXPECT_TRUE(AllNear(RotationFromRollPitchYaw(angles.x(), angles.y(), angles.z()), R, kRoundTripTol));
  }
}

TEST(So3, RollPitchYawAtGimbalLockReconstructsRotation) {
  Rng rng(18);
  for (double pitch : {kPi / 2, -kPi / 2}) {
    for (int i = 0; i < 50; ++i) {
      const Eigen::Matrix3d R =
          RotationFromRollPitchYaw(rng.Uniform(-kPi, kPi), pitch, rng.Uniform(-kPi, kPi));
      const Eigen::Vector3d angles = RollPitchYawFromRotation(R);
      EXPECT_EQ(angles.x(), 0.0);
      EXPECT_NEAR(angles.y(), pitch, kRoundTripTol);
      EXPECT_TRUE(AllNear(RotationFromRollPitchYaw(angles.x(), angles.y(), angles.z()), R, kRoundTripTol));
    }
  }
}

}  // namespace
}  // namespace pgff::lie

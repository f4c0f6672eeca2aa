#include "pgff/imu/propagation.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "imu_test_util.h"
#include "pgff/common/error.h"
#include "pgff/sim/sequence.h"

namespace pgff {
namespace {

using test::ConstantTwistTrajectory;
using test::NoiseFreeImu;
using test::RotationErrorRad;
using test::StampAt;
using test::TruthAt;

ImuParams Params() {
  return ImuParams{};
}

TEST(PropagationTest, ConstantRotationRateGivesTheExactAttitude) {
  ConstantTwistTrajectory::Motion m;
  m.R0 = lie::RotationFromRollPitchYaw(0.2, -0.1, 0.5);
  m.omega_body_rad_s = Eigen::Vector3d(0.3, -0.5, 1.0);
  const ConstantTwistTrajectory trajectory(m, -1.0, 3.0);
  const ImuSamples samples = NoiseFreeImu(trajectory, 200.0, 0.0, 2.5);
  // t_end between samples: the last step uses the interpolated input.
  const PropagationResult r =
      Propagate(TruthAt(trajectory, 0.0), state::Cov::Zero(), samples, StampAt(2.0023), Params());
  const double rot_err = RotationErrorRad(r.state.R_world_imu, trajectory.Evaluate(2.0023).R_world_body);
  const double pos_err = (r.state.p_world_imu - trajectory.Evaluate(2.0023).p_world_body).norm();
  std::printf("[ measure ] constant rotation 2 s: attitude error %.3g rad, position error %.3g m\n", rot_err,
              pos_err);
  EXPECT_LT(rot_err, 1e-12);
  // The specific force rotates in the body, which mid-point inputs integrate to second order.
  EXPECT_LT(pos_err, 1e-4);
  EXPECT_EQ(r.state.stamp_ns, StampAt(2.0023));
}

TEST(PropagationTest, ConstantAccelerationGivesTheExactParabola) {
  ConstantTwistTrajectory::Motion m;
  m.R0 = lie::RotationFromRollPitchYaw(0.1, 0.3, -2.0);
  m.v0_world_mps = Eigen::Vector3d(1.0, -0.5, 0.2);
  m.a_world_mps2 = Eigen::Vector3d(0.8, -0.3, 0.15);
  const ConstantTwistTrajectory trajectory(m, -1.0, 4.0);
  const ImuSamples samples = NoiseFreeImu(trajectory, 100.0, -0.01, 3.5);
  const PropagationResult r =
      Propagate(TruthAt(trajectory, 0.0), state::Cov::Zero(), samples, StampAt(3.0), Params());
  const sim::BodyKinematics truth = trajectory.Evaluate(3.0);
  const double pos_err = (r.state.p_world_imu - truth.p_world_body).norm();
  const double vel_err = (r.state.v_world_imu - truth.v_world_body).norm();
  std::printf("[ measure ] constant acceleration 3 s: position error %.3g m, velocity error %.3g m/s\n",
              pos_err, vel_err);
  EXPECT_LT(pos_err, 1e-9);
  EXPECT_LT(vel_err, 1e-9);
  EXPECT_LT(RotationErrorRad(r.state.R_world_imu, truth.R_world_body), 1e-12);
}

TEST(PropagationTest, PoseListCoversTheWindowAndReproducesTheStates) {
  ConstantTwistTrajectory::Motion m;
  m.omega_body_rad_s = Eigen::Vector3d(0.0, 0.2, 0.8);
  m.a_world_mps2 = Eigen::Vector3d(0.5, 0.0, 0.0);
  const ConstantTwistTrajectory trajectory(m, -1.0, 2.0);
  const ImuSamples samples = NoiseFreeImu(trajectory, 200.0, 0.0, 1.0);
  const TimeNs t0 = StampAt(0.1013), t1 = StampAt(0.2013);
  const PropagationResult r =
      Propagate(TruthAt(trajectory, 0.1013), state::Cov::Zero(), samples, t1, Params());
  ASSERT_EQ(r.poses.size(), 22u);  // start, the 20 samples at 0.105 ... 0.200, end
  EXPECT_EQ(r.poses.front().stamp_ns, t0);
  EXPECT_EQ(r.poses.back().stamp_ns, t1);
  EXPECT_EQ(r.samples_used, 22);  // 0.100 ... 0.205
  for (std::size_t k = 0; k + 1 < r.poses.size(); ++k) {
    // Entry k's motion carried to entry k+1's stamp is entry k+1 (the deskew relies on it).
    const Eigen::Isometry3d T = PoseAt(r.poses[k], r.poses[k + 1].stamp_ns);
    EXPECT_LT((T.translation() - r.poses[k + 1].p_world_imu).norm(), 1e-12);
    EXPECT_LT(RotationErrorRad(T.linear(), r.poses[k + 1].R_world_imu), 1e-12);
  }
  EXPECT_LT((r.poses.back().p_world_imu - r.state.p_world_imu).norm(), 1e-15);
}

/// The true state of the simulator at its trajectory time t (biases 0: noise-free IMU).
NavState SimulatorTruth(const sim::SequenceSimulator& simulator, double t_s) {
  const sim::BodyKinematics k = simulator.trajectory().Evaluate(t_s);
  NavState x;
  x.stamp_ns = simulator.params().start_stamp_ns + SecondsToNs(t_s);
  x.R_world_imu = k.R_world_body;
  x.p_world_imu = k.p_world_body;
  x.v_world_imu = k.v_world_body;
  return x;
}

TEST(PropagationTest, NoiseFreeSimulatorImuFollowsGroundTruthFor10s) {
  sim::SimulationParams p;
  p.world = "mixed";
  p.sensor = "vlp16";
  p.duration_s = 30.0;
  p.noise = false;
  p.seed = 5;
  const sim::SequenceSimulator simulator(p);
  const ImuSamples& samples = simulator.imu().samples;
  const Trajectory gt = simulator.GroundTruthAtScanEnds();
  constexpr std::size_t kFirst = 199;  // scan ends 20 s ... 30 s: walking, not the start from rest
  NavState x = SimulatorTruth(simulator, 20.0);
  ASSERT_EQ(x.stamp_ns, gt.stamps_ns[kFirst]);
  const NavState start = x;
  state::Cov P = state::Cov::Zero();
  double worst_pos = 0.0, worst_rot = 0.0, path_m = 0.0, max_rate = 0.0;
  for (std::size_t i = kFirst + 1; i < gt.Size(); ++i) {  // scan by scan, as the odometry calls it
    const PropagationResult r = Propagate(x, P, samples, gt.stamps_ns[i], ImuParams{});
    ASSERT_EQ(r.gaps, 0);
    for (const ImuPoseSample& pose : r.poses) max_rate = std::max(max_rate, pose.omega_imu_rad_s.norm());
    x = r.state;
    P = r.P;
    path_m += (gt.poses[i].translation() - gt.poses[i - 1].translation()).norm();
    worst_pos = std::max(worst_pos, (x.p_world_imu - gt.poses[i].translation()).norm());
    worst_rot = std::max(worst_rot, RotationErrorRad(x.R_world_imu, gt.poses[i].linear()));
  }
  std::printf(
      "[ measure ] noise-free 10 s (%.1f m path, max rate %.2f rad/s): worst position error %.3g m, "
      "attitude %.3g rad\n",
      path_m, max_rate, worst_pos, worst_rot);
  EXPECT_GT(path_m, 10.0);
  EXPECT_LT(worst_pos, 0.01);
  EXPECT_LT(worst_rot, 1e-4);
  // Chunked propagation equals one call (the scan ends fall on sample stamps).
  const PropagationResult once =
      Propagate(start, state::Cov::Zero(), samples, gt.stamps_ns.back(), ImuParams{});
  EXPECT_LT((once.state.p_world_imu - x.p_world_imu).norm(), 1e-9);
  EXPECT_LT((once.P - P).norm(), 1e-9 * P.norm());
}

TEST(PropagationTest, OutOfOrderSampleIsAnErrorNamingIt) {
  ImuSamples samples(10);
  for (int k = 0; k < 10; ++k) samples[k].stamp_ns = StampAt(0.01 * k);
  std::swap(samples[6].stamp_ns, samples[7].stamp_ns);
  try {
    Propagate(NavState{.stamp_ns = StampAt(0.0)}, state::Cov::Zero(), samples, StampAt(0.09), Params());
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("IMU sample 7"), std::string::npos) << what;
    EXPECT_NE(what.find("sample 6"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(StampAt(0.06))), std::string::npos) << what;
  }
}

TEST(PropagationTest, GapsAreCountedWithTheLongest) {
  ConstantTwistTrajectory::Motion m;
  m.a_world_mps2 = Eigen::Vector3d(0.4, 0.1, 0.0);
  const ConstantTwistTrajectory trajectory(m, -1.0, 2.0);
  ImuSamples samples = NoiseFreeImu(trajectory, 100.0, 0.0, 1.0);
  samples.erase(samples.begin() + 30, samples.begin() + 42);  // 0.30 .. 0.41 missing: 0.13 s gap
  samples.erase(samples.begin() + 60, samples.begin() + 63);  // 0.72 .. 0.74 missing: 0.04 s, not > max
  samples.erase(samples.begin() + 70, samples.begin() + 76);  // 0.85 .. 0.90 missing: 0.07 s gap
  ImuParams params;
  params.max_gap_s = 0.05;
  const PropagationResult r =
      Propagate(TruthAt(trajectory, 0.0), state::Cov::Zero(), samples, StampAt(1.0), params);
  EXPECT_EQ(r.gaps, 2);
  EXPECT_NEAR(r.longest_gap_s, 0.13, 1e-9);
  EXPECT_DOUBLE_EQ(r.extrapolated_s, 0.0);
  // Constant specific force: the gap costs nothing here.
  EXPECT_LT((r.state.p_world_imu - trajectory.Evaluate(1.0).p_world_body).norm(), 1e-9);
}

TEST(PropagationTest, DuplicateStampsAreSkippedAndCounted) {
  ConstantTwistTrajectory::Motion m;
  m.a_world_mps2 = Eigen::Vector3d(0.0, 0.3, 0.0);
  const ConstantTwistTrajectory trajectory(m, -1.0, 2.0);
  ImuSamples samples = NoiseFreeImu(trajectory, 100.0, 0.0, 0.5);
  ImuSample bogus = samples[20];
  bogus.accel_mps2 += Eigen::Vector3d(100.0, 0.0, 0.0);  // would ruin the result if used
  samples.insert(samples.begin() + 21, bogus);
  samples.insert(samples.begin() + 21, bogus);
  const PropagationResult r =
      Propagate(TruthAt(trajectory, 0.0), state::Cov::Zero(), samples, StampAt(0.5), Params());
  EXPECT_EQ(r.duplicates_skipped, 2);
  EXPECT_EQ(r.samples_used, 51);
  EXPECT_LT((r.state.p_world_imu - trajectory.Evaluate(0.5).p_world_body).norm(), 1e-9);
}

TEST(PropagationTest, RateChangeNeedsNothingSpecial) {
  ConstantTwistTrajectory::Motion m;
  m.a_world_mps2 = Eigen::Vector3d(-0.2, 0.5, 0.3);
  m.v0_world_mps = Eigen::Vector3d(0.5, 0.0, 0.0);
  const ConstantTwistTrajectory trajectory(m, -1.0, 3.0);
  ImuSamples samples = NoiseFreeImu(trajectory, 100.0, 0.0, 1.0);
  const ImuSamples fast = NoiseFreeImu(trajectory, 400.0, 1.0025, 2.0);
  samples.insert(samples.end(), fast.begin(), fast.end());
  const PropagationResult r =
      Propagate(TruthAt(trajectory, 0.0), state::Cov::Zero(), samples, StampAt(2.0), Params());
  EXPECT_EQ(r.gaps, 0);
  EXPECT_LT((r.state.p_world_imu - trajectory.Evaluate(2.0).p_world_body).norm(), 1e-9);
  EXPECT_LT((r.state.v_world_imu - trajectory.Evaluate(2.0).v_world_body).norm(), 1e-9);
}

TEST(PropagationTest, EndsWithoutBracketingSamplesAreExtrapolatedAndReported) {
  ConstantTwistTrajectory::Motion m;
  m.a_world_mps2 = Eigen::Vector3d(0.2, 0.0, 0.0);
  const ConstantTwistTrajectory trajectory(m, -1.0, 2.0);
  const ImuSamples samples = NoiseFreeImu(trajectory, 100.0, 0.1, 0.5);
  const PropagationResult r =
      Propagate(TruthAt(trajectory, 0.0), state::Cov::Zero(), samples, StampAt(0.6), Params());
  EXPECT_NEAR(r.extrapolated_s, 0.2, 1e-9);
  EXPECT_EQ(r.gaps, 2);  // 0.1 s before the first sample, 0.1 s after the last
  EXPECT_LT((r.state.p_world_imu - trajectory.Evaluate(0.6).p_world_body).norm(), 1e-9);
}

TEST(PropagationTest, EmptySamplesAreAnInputError) {
  EXPECT_THROW(Propagate(NavState{}, state::Cov::Zero(), {}, 10, Params()), InputError);
}

TEST(PropagationTest, AccelScaleMultipliesTheSamples) {
  ConstantTwistTrajectory::Motion m;
  m.a_world_mps2 = Eigen::Vector3d(0.3, 0.0, 0.0);
  const ConstantTwistTrajectory trajectory(m, -1.0, 2.0);
  ImuSamples samples = NoiseFreeImu(trajectory, 100.0, 0.0, 1.0);
  for (ImuSample& s : samples) s.accel_mps2 /= 9.80665;  // an IMU reporting g
  ImuParams params;
  params.accel_scale = 9.80665;
  const PropagationResult r =
      Propagate(TruthAt(trajectory, 0.0), state::Cov::Zero(), samples, StampAt(1.0), params);
  EXPECT_LT((r.state.p_world_imu - trajectory.Evaluate(1.0).p_world_body).norm(), 1e-9);
}

}  // namespace
}  // namespace pgff

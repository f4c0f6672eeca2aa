// End to end (issue 7): a simulated sequence exported as KITTI and as NCLT and read back through the
// loaders gives the points, stamps, IMU and ground truth of the simulator's own format (NCLT points within
// its 5 mm quantisation).
#include <gtest/gtest.h>

#include "loader_fixtures.h"
#include "pgff/lie/so3.h"
#include "pgff/loaders/nclt.h"
#include "pgff/loaders/open_sequence.h"
#include "pgff/loaders/sim_writer.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

using test::MaxDiff;

constexpr float kNcltQuantisationM = 0.0025f + 1e-5f;  // half of 5 mm, plus float rounding at 100 m

sim::SimulationParams ShortCorridorOnTheNcltRig() {
  sim::SimulationParams p;
  p.world = "corridor";
  p.sensor = "vlp16";
  p.duration_s = 1.5;
  p.seed = 7;
  const Eigen::Isometry3d T = NcltImuLidar();  // NCLT files carry no extrinsic: the rig must be NCLT's
  p.t_imu_lidar_m = T.translation();
  p.rpy_imu_lidar_deg = lie::RollPitchYawFromRotation(T.linear()) * 180.0 / M_PI;
  return p;
}

struct Sources {
  std::unique_ptr<SequenceSource> sim, kitti, nclt;
};

class ExportRoundTripTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(test::MakeTempDir("export_roundtrip"));
    sim::SequenceSimulator simulator(ShortCorridorOnTheNcltRig());
    SimWriteOptions options;
    options.export_kitti = true;
    options.export_nclt = true;
    summary_ = WriteSimulation(simulator, *dir_, options);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }

  static Sources Open() {
    return {OpenSequence(*dir_), OpenSequence(*dir_ / "kitti"), OpenSequence(*dir_ / "nclt")};
  }

  static std::filesystem::path* dir_;
  static SimWriteSummary summary_;
};

std::filesystem::path* ExportRoundTripTest::dir_ = nullptr;
SimWriteSummary ExportRoundTripTest::summary_;

TEST_F(ExportRoundTripTest, FormatsAreDetectedAndDescribeTheSameSequence) {
  ASSERT_EQ(summary_.frames, 15u);
  EXPECT_EQ(summary_.nclt_dropped_points, 0u);
  const Sources s = Open();
  EXPECT_EQ(s.sim->Info().format, "sim");
  EXPECT_EQ(s.kitti->Info().format, "kitti");
  EXPECT_EQ(s.nclt->Info().format, "nclt");
  for (const SequenceSource* source : {s.kitti.get(), s.nclt.get()}) {
    EXPECT_EQ(source->Info().num_frames, 15u);
    EXPECT_TRUE(source->Info().has_imu);
    EXPECT_TRUE(source->Info().has_ground_truth);
    EXPECT_LT(MaxDiff(source->Info().T_imu_lidar, s.sim->Info().T_imu_lidar), 1e-9);
  }
  EXPECT_TRUE(s.kitti->Info().has_point_time);
  EXPECT_FALSE(s.nclt->Info().has_point_time);  // velodyne_sync has none
}

TEST_F(ExportRoundTripTest, PointsAndStampsMatchTheSimulatorsFormat) {
  const Sources s = Open();
  TimeNs origin = 0;
  for (std::size_t i = 0; i < 15; ++i) {
    const auto sim = s.sim->Next(), kitti = s.kitti->Next(), nclt = s.nclt->Next();
    ASSERT_TRUE(sim && kitti && nclt) << i;
    if (i == 0) origin = sim->scan.start_stamp_ns;
    // KITTI: float32 exact, stamps on the clock of times.txt (0 = the first sweep start).
    EXPECT_EQ(kitti->scan.points_lidar, sim->scan.points_lidar) << i;
    EXPECT_EQ(kitti->scan.time_offset_s, sim->scan.time_offset_s) << i;
    EXPECT_EQ(kitti->scan.start_stamp_ns, sim->scan.start_stamp_ns - origin) << i;
    EXPECT_EQ(kitti->scan.EndStampNs(), sim->scan.EndStampNs() - origin) << i;
    // NCLT: absolute microsecond stamps, 5 mm quantisation, intensity as uint8, ring as laser id.
    EXPECT_EQ(nclt->scan.start_stamp_ns, sim->scan.start_stamp_ns) << i;
    EXPECT_EQ(nclt->scan.EndStampNs(), sim->scan.EndStampNs()) << i;
    ASSERT_EQ(nclt->scan.Size(), sim->scan.Size()) << i;
    float worst = 0.f;
    for (std::size_t k = 0; k < sim->scan.Size(); ++k) {
      worst = std::max(worst, (nclt->scan.points_lidar[k] - sim->scan.points_lidar[k]).cwiseAbs().maxCoeff());
      ASSERT_NEAR(nclt->scan.intensity[k], sim->scan.intensity[k], 0.5f) << i << " " << k;
      ASSERT_EQ(nclt->scan.ring[k], sim->scan.ring[k]) << i << " " << k;
    }
    EXPECT_LE(worst, kNcltQuantisationM) << i;
  }
  EXPECT_FALSE(s.sim->Next() || s.kitti->Next() || s.nclt->Next());
}

TEST_F(ExportRoundTripTest, ImuAndGroundTruthMatchTheSimulatorsFormat) {
  const Sources s = Open();
  const Eigen::Isometry3d T_imu_lidar = s.sim->Info().T_imu_lidar;
  Eigen::Isometry3d T_lidar0_world = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < 15; ++i) {
    const auto sim = s.sim->Next(), kitti = s.kitti->Next(), nclt = s.nclt->Next();
    ASSERT_TRUE(sim && kitti && nclt) << i;
    ASSERT_TRUE(sim->T_world_body_gt && kitti->T_world_body_gt && nclt->T_world_body_gt) << i;
    if (i == 0) T_lidar0_world = (*sim->T_world_body_gt * T_imu_lidar).inverse();
    // NCLT keeps the world (z-down and back); KITTI's world is the LiDAR frame at the end of scan 0.
    EXPECT_LT(MaxDiff(*nclt->T_world_body_gt, *sim->T_world_body_gt), 1e-9) << i;
    EXPECT_LT(MaxDiff(*kitti->T_world_body_gt, T_lidar0_world * *sim->T_world_body_gt), 1e-9) << i;
    ASSERT_EQ(kitti->imu.size(), sim->imu.size()) << i;
    ASSERT_EQ(nclt->imu.size(), sim->imu.size()) << i;
    for (std::size_t k = 0; k < sim->imu.size(); ++k) {
      EXPECT_EQ(nclt->imu[k].stamp_ns, sim->imu[k].stamp_ns);
      EXPECT_LT((nclt->imu[k].gyro_rad_s - sim->imu[k].gyro_rad_s).norm(), 1e-12);
      EXPECT_LT((nclt->imu[k].accel_mps2 - sim->imu[k].accel_mps2).norm(), 1e-12);
      EXPECT_LT((kitti->imu[k].accel_mps2 - sim->imu[k].accel_mps2).norm(), 1e-12);
    }
  }
}

}  // namespace
}  // namespace pgff::loaders

// End to end: simulate -> write (sim format + KITTI export) -> read back gives the simulator's data.
#include <gtest/gtest.h>

#include <fstream>

#include "pgff/common/trajectory_io.h"
#include "pgff/loaders/sim_format.h"
#include "pgff/loaders/sim_writer.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

sim::SimulationParams ShortCorridor() {
  sim::SimulationParams p;
  p.world = "corridor";
  p.sensor = "vlp16";
  p.duration_s = 1.5;
  p.seed = 7;
  p.rpy_imu_lidar_deg = Eigen::Vector3d(0, 0, 90);  // a non-trivial extrinsic must survive the round trip
  return p;
}

std::vector<float> ReadFloats(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<float> out;
  float v;
  while (in.read(reinterpret_cast<char*>(&v), sizeof v)) out.push_back(v);
  return out;
}

TEST(SimRoundTripTest, SimFormatAndKittiExportReadBackToTheSimulatedData) {
  const auto dir = test::MakeTempDir("simrt");
  sim::SequenceSimulator simulator(ShortCorridor());
  SimWriteOptions options;
  options.export_kitti = true;
  const SimWriteSummary summary = WriteSimulation(simulator, dir, options);
  ASSERT_EQ(summary.frames, 15u);

  sim::SequenceSimulator again(ShortCorridor());  // the same seed: the same sequence
  const Trajectory gt = again.GroundTruthAtScanEnds();
  auto source = OpenSimSequence(dir);
  EXPECT_TRUE(source->Info().T_imu_lidar.isApprox(ShortCorridor().T_imu_lidar(), 1e-12));
  const Eigen::Isometry3d T_lidar0_world = (gt.poses[0] * ShortCorridor().T_imu_lidar()).inverse();
  const Trajectory kitti_poses = pgff::ReadKitti(dir / "kitti" / "poses.txt");
  ASSERT_EQ(kitti_poses.Size(), 15u);
  std::size_t imu_samples = 0;
  for (std::size_t i = 0; i < summary.frames; ++i) {
    const auto frame = source->Next();
    ASSERT_TRUE(frame);
    const Scan expected = again.SimulateFrame(i);
    ASSERT_EQ(frame->scan.Size(), expected.Size()) << "frame " << i;
    EXPECT_EQ(frame->scan.points_lidar, expected.points_lidar);
    EXPECT_EQ(frame->scan.time_offset_s, expected.time_offset_s);
    EXPECT_EQ(frame->scan.start_stamp_ns, expected.start_stamp_ns);
    EXPECT_EQ(frame->scan.EndStampNs(), again.ScanEndStamp(i));
    ASSERT_TRUE(frame->T_world_body_gt);
    EXPECT_TRUE(frame->T_world_body_gt->isApprox(gt.poses[i], 1e-9));
    imu_samples += frame->imu.size();
    // KITTI layout: same points (x y z reflectance), poses relative to the LiDAR at the end of scan 0.
    const std::vector<float> xyzi = ReadFloats(dir / "kitti" / "velodyne" / fmt::format("{:06d}.bin", i));
    ASSERT_EQ(xyzi.size(), 4 * expected.Size());
    EXPECT_FLOAT_EQ(xyzi[4], expected.points_lidar[1].x());
    EXPECT_FLOAT_EQ(xyzi[7], expected.intensity[1] / 255.f);
    const Eigen::Isometry3d T_lidar0_lidar = T_lidar0_world * gt.poses[i] * ShortCorridor().T_imu_lidar();
    EXPECT_LT((kitti_poses.poses[i].matrix() - T_lidar0_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  }
  EXPECT_FALSE(source->Next());
  EXPECT_EQ(imu_samples, again.imu().samples.size());
}

}  // namespace
}  // namespace pgff::loaders

#include "pgff/loaders/kitti_export.h"

#include <fmt/format.h>

#include <vector>

#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

template <typename T>
void WriteBinary(const fs::path& path, const std::vector<T>& values) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !out.write(reinterpret_cast<const char*>(values.data()),
                         static_cast<std::streamsize>(values.size() * sizeof(T)))) {
    throw RuntimeError(fmt::format("{}: cannot write", path.string()));
  }
}

std::ofstream OpenText(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw RuntimeError(fmt::format("{}: cannot open for writing", path.string()));
  return out;
}

}  // namespace

KittiExportWriter::KittiExportWriter(const fs::path& dir, const Eigen::Isometry3d& T_imu_lidar)
    : dir_(dir), T_imu_lidar_(T_imu_lidar) {
  fs::create_directories(dir_ / "velodyne");
  fs::create_directories(dir_ / "velodyne_times");
  times_ = OpenText(dir_ / "times.txt");
}

void KittiExportWriter::WriteFrame(std::size_t index, const Scan& scan,
                                   const Eigen::Isometry3d& T_world_imu_end) {
  PGFF_CHECK(index == poses_lidar0_.Size(), "KITTI frames must be consecutive (got {} after {})", index,
             poses_lidar0_.Size());
  if (!have_origin_) {
    origin_ns_ = scan.start_stamp_ns;
    T_lidar0_world_ = (T_world_imu_end * T_imu_lidar_).inverse();
    have_origin_ = true;
  }
  std::vector<float> xyzi(scan.Size() * 4);
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    xyzi[4 * i + 0] = scan.points_lidar[i].x();
    xyzi[4 * i + 1] = scan.points_lidar[i].y();
    xyzi[4 * i + 2] = scan.points_lidar[i].z();
    xyzi[4 * i + 3] = scan.HasIntensity() ? scan.intensity[i] / 255.f : 0.f;
  }
  const std::string name = fmt::format("{:06d}.bin", index);
  WriteBinary(dir_ / "velodyne" / name, xyzi);
  if (scan.HasTime()) WriteBinary(dir_ / "velodyne_times" / name, scan.time_offset_s);
  times_ << fmt::format("{:.9f}\n", NsToSeconds(scan.start_stamp_ns - origin_ns_));
  poses_lidar0_.poses.push_back(T_lidar0_world_ * T_world_imu_end * T_imu_lidar_);
}

void KittiExportWriter::WriteImu(const ImuSamples& samples) {
  std::ofstream out = OpenText(dir_ / "imu.txt");
  for (const ImuSample& s : samples) {
    out << fmt::format("{:.9f} {} {} {} {} {} {}\n", NsToSeconds(s.stamp_ns - origin_ns_), s.gyro_rad_s.x(),
                       s.gyro_rad_s.y(), s.gyro_rad_s.z(), s.accel_mps2.x(), s.accel_mps2.y(),
                       s.accel_mps2.z());
  }
}

void KittiExportWriter::Finish() {
  pgff::WriteKitti(dir_ / "poses.txt", poses_lidar0_);
  std::ofstream calib = OpenText(dir_ / "calib.txt");
  const char* identity34 = "1 0 0 0 0 1 0 0 0 0 1 0";
  for (const char* name : {"P0", "P1", "P2", "P3"}) calib << name << ": " << identity34 << '\n';
  calib << "Tr: " << identity34 << '\n';
  std::ofstream extrinsic = OpenText(dir_ / "T_imu_lidar.txt");
  for (int r = 0; r < 4; ++r) {
    const auto row = T_imu_lidar_.matrix().row(r);
    extrinsic << fmt::format("{} {} {} {}\n", row(0), row(1), row(2), row(3));
  }
}

}  // namespace pgff::loaders

#include "pgff/loaders/nclt_export.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/binary_io.h"
#include "pgff/common/error.h"
#include "pgff/lie/so3.h"
#include "pgff/loaders/nclt.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

std::int64_t Utime(TimeNs stamp_ns) {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(stamp_ns) / 1000.0));
}

bool Encodable(float v) {
  return std::isfinite(v) && v >= kNcltOffsetM && v <= kNcltOffsetM + 65535 * kNcltScaleM;
}

void AppendHit(std::vector<char>& out, const Eigen::Vector3f& p, float intensity, std::uint16_t ring) {
  const std::uint16_t xyz[3] = {NcltEncode(p.x()), NcltEncode(p.y()), NcltEncode(p.z())};
  const char* raw = reinterpret_cast<const char*>(xyz);
  out.insert(out.end(), raw, raw + sizeof xyz);
  out.push_back(static_cast<char>(static_cast<std::uint8_t>(std::clamp(std::lround(intensity), 0L, 255L))));
  out.push_back(static_cast<char>(static_cast<std::uint8_t>(std::min<std::uint16_t>(ring, 255))));
}

std::ofstream OpenText(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw RuntimeError(fmt::format("{}: cannot open for writing", path.string()));
  return out;
}

}  // namespace

NcltExportWriter::NcltExportWriter(const fs::path& dir, const Eigen::Isometry3d& T_imu_lidar) : dir_(dir) {
  if ((T_imu_lidar.matrix() - NcltImuLidar().matrix()).cwiseAbs().maxCoeff() > 1e-6) {
    throw InputError(
        "the NCLT export needs the NCLT rig: T_imu_lidar must be NCLT's ms25-to-velodyne extrinsic "
        "(NcltImuLidar()), because NCLT files carry no extrinsic and the reader applies that one");
  }
  fs::create_directories(dir_ / "velodyne_sync");
}

void NcltExportWriter::WriteFrame(const Scan& scan) {
  const Eigen::Matrix3f F = NcltFlip().cast<float>();
  std::vector<char> bytes;
  bytes.reserve(scan.Size() * kNcltPointBytes);
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    const Eigen::Vector3f p = F * scan.points_lidar[i];
    if (!Encodable(p.x()) || !Encodable(p.y()) || !Encodable(p.z())) {
      ++dropped_points_;
      continue;
    }
    AppendHit(bytes, p, scan.HasIntensity() ? scan.intensity[i] : 0.f, scan.HasRing() ? scan.ring[i] : 0);
  }
  const fs::path path = dir_ / "velodyne_sync" / fmt::format("{}.bin", Utime(scan.start_stamp_ns));
  WriteFileBytes(path, bytes.data(), bytes.size());
}

void NcltExportWriter::WriteImu(const ImuSamples& samples) {
  std::ofstream out = OpenText(dir_ / "ms25.csv");
  const Eigen::Matrix3d F = NcltFlip();
  for (const ImuSample& s : samples) {
    const Eigen::Vector3d a = F * s.accel_mps2, w = F * s.gyro_rad_s;
    out << fmt::format("{},0,0,0,{},{},{},{},{},{}\n", Utime(s.stamp_ns), a.x(), a.y(), a.z(), w.x(), w.y(),
                       w.z());
  }
}

void NcltExportWriter::WriteGroundTruth(const Trajectory& T_world_imu) {
  PGFF_CHECK(T_world_imu.HasStamps(), "the NCLT ground truth needs stamps");
  std::ofstream out = OpenText(dir_ / "groundtruth.csv");
  const Eigen::Isometry3d T_ms25_body = NcltBodyMs25().inverse();
  for (std::size_t k = 0; k < T_world_imu.Size(); ++k) {
    // NcltToPgff is its own inverse (F = F^-1): it also takes pgff's frames back to NCLT's.
    const Eigen::Isometry3d T_world_body = NcltToPgff(T_world_imu.poses[k]) * T_ms25_body;
    const Eigen::Vector3d t = T_world_body.translation();
    const Eigen::Vector3d rpy = lie::RollPitchYawFromRotation(T_world_body.linear());
    out << fmt::format("{},{},{},{},{},{},{}\n", Utime(T_world_imu.stamps_ns[k]), t.x(), t.y(), t.z(),
                       rpy.x(), rpy.y(), rpy.z());
  }
}

}  // namespace pgff::loaders

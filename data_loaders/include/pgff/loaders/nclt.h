// NCLT (University of Michigan North Campus Long-Term), files as distributed:
//   velodyne_sync/<utime>.bin  one HDL-32E sweep, 8 bytes per point, little-endian: uint16 x, y, z
//                              (m = raw * 0.005 - 100; UNSIGNED: raw > 32767 is a coordinate > +63.835 m),
//                              uint8 intensity, uint8 laser id; <utime> = UNIX time in microseconds
//   velodyne_hits.bin          packet stream: 4 x uint16 magic 44444 (0xAD9C), uint32 num_hits, uint64
//                              utime (us), 4 bytes padding, then num_hits hits of the same 8 bytes
//                              (layout of NCLT's read_vel_hits.py; not checked against a real file here)
//   ms25.csv                   no header: utime, mag x y z (Gauss), accel x y z (m/s^2), rot r p h (rad/s)
//   groundtruth_<date>.csv     no header: utime, x, y, z, roll, pitch, heading (m, rad; NED-style world);
//                              rows with NaN (the first ones) are skipped
// Searched beside the INPUT folder (its name is the date) and where NCLT's archives unpack:
//   ms25.csv: INPUT/, INPUT/../sensor_data/<date>/, INPUT/../../sensor_data/<date>/
//   ground truth: INPUT/groundtruth.csv, INPUT/groundtruth_<date>.csv, INPUT/../ground_truth/,
//   INPUT/../../ground_truth/, INPUT/../ (groundtruth_<date>.csv).
//
// Frames. NCLT's body frame, IMU (ms25) frame and velodyne frame are z-down (x forward, y right, z down
// for the body; the velodyne frame is the body frame turned by about -90 deg of yaw); poses are ssc
// [x y z roll pitch yaw] with R = Rz(yaw) Ry(pitch) Rx(roll). pgff works z-up, so every NCLT frame A is
// replaced by A' with p_A' = F p_A, F = diag(1, -1, -1) (a rotation by pi about x), applied consistently:
//   points   p_lidar = F p_velodyne                         (KISS-ICP's (x, -y, -z))
//   IMU      gyro = F rot_rph, accel = F accel              (ms25 axes are the body axes: x_body_ms25
//                                                            has no rotation)
//   GT       T_world'_imu' = F T_world_body T_body_ms25 F   (T_world'_lidar' with T_body_velodyne when
//                                                            there is no ms25.csv)
//   T_imu_lidar = F T_body_ms25^-1 T_body_velodyne F
// with the NCLT paper's extrinsics x_body_velodyne = [0.002, -0.004, -0.957, 0.807, 0.166, -90.703 deg]
// and x_body_ms25 = [-0.11, -0.18, -0.71, 0, 0, 0]. The accelerometer is taken as specific force (about
// -9.81 m/s^2 on z at rest in the z-down ms25 frame, +9.81 after F); `pgff inspect` prints the mean
// acceleration so this can be checked on a real log.
// Timing: a velodyne_sync file's utime is taken as the sweep start (NCLT does not say which instant it
// is), the sweep lasting the median spacing of the files; velodyne_sync has no per-point time. With
// velodyne_hits.bin ("nclt-hits") sweeps are cut where the packets' azimuth wraps around (+-pi in the
// velodyne frame) and every point gets its packet's utime (per-packet time, ~0.5 ms resolution).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "pgff/common/scan.h"
#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

inline constexpr std::size_t kNcltPointBytes = 8;
inline constexpr std::size_t kNcltPacketHeaderBytes = 24;
inline constexpr std::uint16_t kNcltHitsMagic = 44444;
inline constexpr double kNcltScaleM = 0.005;
inline constexpr double kNcltOffsetM = -100.0;

/// raw * 0.005 - 100 (metres).
inline double NcltDecode(std::uint16_t raw) {
  return raw * kNcltScaleM + kNcltOffsetM;
}
/// The nearest raw value of a coordinate in metres; throws InputError outside [-100, 227.675] m.
std::uint16_t NcltEncode(double metres);

/// Decodes a velodyne_sync file in NCLT's own velodyne frame (no axis change): positions, intensity
/// (0-255), ring = laser id. Throws InputError naming the file when its size is not a multiple of 8.
Scan ReadNcltSyncScan(const std::filesystem::path& path);

/// F = diag(1, -1, -1): NCLT's z-down frames to pgff's z-up ones (see above).
Eigen::Matrix3d NcltFlip();
/// F T F for a transform between two NCLT frames.
Eigen::Isometry3d NcltToPgff(const Eigen::Isometry3d& T_nclt);
/// The 4x4 of an ssc pose [x y z roll pitch yaw] (m, rad): R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d SscToIsometry(double x, double y, double z, double roll, double pitch, double yaw);
Eigen::Isometry3d NcltBodyVelodyne();
Eigen::Isometry3d NcltBodyMs25();
/// pgff's T_imu_lidar for NCLT: F T_body_ms25^-1 T_body_velodyne F.
Eigen::Isometry3d NcltImuLidar();

/// One packet of velodyne_hits.bin, hits in NCLT's velodyne frame.
struct NcltHitsPacket {
  std::uint64_t utime_us = 0;
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint8_t> intensity, laser;
};

/// Sequential reader of velodyne_hits.bin (files of many GB: one packet at a time).
class NcltHitsReader {
 public:
  explicit NcltHitsReader(const std::filesystem::path& path);
  /// The next packet; false at the end of the file. Throws InputError naming the file, the packet index and
  /// the byte offset on a bad magic or a truncated packet.
  bool Next(NcltHitsPacket& packet);

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::uint64_t file_size_ = 0;  ///< to check a packet's hit count before allocating for it
  std::uint64_t offset_ = 0;
  std::size_t packets_ = 0;
};

/// Opens an NCLT date folder; `use_hits` cuts the sweeps from velodyne_hits.bin instead of velodyne_sync/.
std::unique_ptr<SequenceSource> OpenNclt(const std::filesystem::path& dir, bool use_hits);

}  // namespace pgff::loaders

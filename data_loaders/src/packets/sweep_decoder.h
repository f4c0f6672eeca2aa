// The packet level of sensor recordings (Velodyne and Ouster, from pcaps or from ROS packet topics): raw
// UDP payloads in, completed sweeps (Scan with per-point time, intensity and ring) and IMU samples out.
// The same decoder serves a pcap (packets_source) and a bag's packet topics (logs/), so a bag and the pcap
// of the same recording decode to the same points.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bag/byte_span.h"
#include "pgff/common/imu.h"
#include "pgff/common/scan.h"

namespace pgff::loaders {

/// What a payload is. Velodyne: data packets (UDP 2368) are kLidar, position packets (UDP 8308) kImu;
/// Ouster: lidar packets (udp_port_lidar, 7502) kLidar, IMU packets (udp_port_imu, 7503) kImu.
enum class PacketKind { kLidar, kImu };

class SweepDecoder {
 public:
  virtual ~SweepDecoder() = default;

  /// Feeds one payload received at `host_stamp_ns` (pcap capture time or the ROS message stamp).
  /// Appends the sweeps this packet completed (frame splitting: azimuth wrap for Velodyne, frame id
  /// change for Ouster) to `sweeps` and the IMU samples it carried to `imu`. Throws InputError naming
  /// `what` (file and packet index) and what was expected for a payload of the wrong size or profile.
  virtual void AddPacket(PacketKind kind, ByteSpan payload, TimeNs host_stamp_ns, const std::string& what,
                         std::vector<Scan>& sweeps, ImuSamples& imu) = 0;
  /// The last, incomplete sweep (after the final packet), if it has points.
  virtual std::optional<Scan> Finish() = 0;

  /// "VLP-16", "HDL-32E", "OS-1-64", ...
  virtual std::string Model() const = 0;
  /// T_imu_lidar from the sensor's own metadata (Ouster: imu_to_sensor^-1 * lidar_to_sensor, metres);
  /// nullopt when the sensor does not say (Velodyne).
  virtual std::optional<Eigen::Isometry3d> ExtrinsicImuLidar() const { return std::nullopt; }
  /// Where the per-point time comes from ("Velodyne firing timing table, VLP-16").
  virtual std::string PointTimeNote() const = 0;
  /// Non-fatal things a user must know (packets dropped, unknown return mode, ...), counted.
  virtual std::vector<std::string> Warnings() const { return {}; }
};

}  // namespace pgff::loaders

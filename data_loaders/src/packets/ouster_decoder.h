// Ouster lidar + IMU packets -> sweeps and IMU samples (SweepDecoder), for a pcap and for a ROS bag's
// packet topics alike. What it delivers:
//   points   in the LIDAR frame of the metadata (Ouster's "lidar coordinate frame": z up along the
//            rotation axis, x towards encoder angle 0, which faces the connector; the sensor frame is it
//            turned by lidar_to_sensor_transform, Rz(pi) on every model here), metres, as ouster-sdk's
//            make_xyz_lut computes them with an identity transform: for row u (beam) and measurement id m,
//            encoder angle theta_e = 2 pi (1 - m / columns_per_frame), theta_a = -azimuth_u, phi =
//            altitude_u, direction d = (cos(theta_e + theta_a) cos phi, sin(theta_e + theta_a) cos phi,
//            sin phi), beam origin offset o = (cos(theta_e) b_x - d_x n, sin(theta_e) b_x - d_y n,
//            b_z - d_z n) with b = beam_to_lidar translation and n = |(b_x, b_z)|, point = (range d + o) mm.
//            Range 0 (no return) is dropped; columns whose status says invalid are dropped. Dual-return
//            profiles: the first (strongest) return only.
//   ring     the row (0 = the highest beam), staggered as the sensor sends it (no destaggering needed).
//   intensity SIGNAL (photon counts) when the profile carries it, REFLECTIVITY otherwise
//            (RNG15_RFL8_NIR8 and the other low-data-rate profiles).
//   time     sensor column timestamps; start_stamp_ns = the sweep's earliest column, time_offset_s =
//            column timestamp - that; duration = latest - earliest column. Sensor time is put on the host
//            clock by one offset fixed at the first packet (host stamp - sensor stamp), so lidar and IMU
//            keep the sensor's relative timing.
//   sweeps   split when the frame id (or the init id) of the packets changes, or when a frame id repeats
//            for more points than one frame holds (duplicated packets: closed and counted).
//   IMU      in the IMU frame: LEGACY g -> m/s^2 (9.80665), deg/s -> rad/s, stamp = gyro read time;
//            ACCEL32_GYRO32_NMEA every valid measurement (already m/s^2 and rad/s).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "packets/ouster_metadata.h"
#include "packets/ouster_packet.h"
#include "packets/sweep_decoder.h"

namespace pgff::loaders {

class OusterDecoder : public SweepDecoder {
 public:
  explicit OusterDecoder(OusterMetadata metadata);
  /// From the metadata JSON text (a bag's /os_node/metadata std_msgs/String); `source` names it in errors.
  OusterDecoder(std::string_view metadata_json, const std::string& source);

  void AddPacket(PacketKind kind, ByteSpan payload, TimeNs host_stamp_ns, const std::string& what,
                 std::vector<Scan>& sweeps, ImuSamples& imu) override;
  std::optional<Scan> Finish() override;
  std::string Model() const override { return metadata_.prod_line; }
  /// imu_to_sensor^-1 * lidar_to_sensor, translations mm -> m.
  std::optional<Eigen::Isometry3d> ExtrinsicImuLidar() const override;
  std::string PointTimeNote() const override;
  std::vector<std::string> Warnings() const override;

  const OusterMetadata& Metadata() const { return metadata_; }
  const OusterPacketFormat& Format() const { return format_; }
  /// The frame id of each sweep returned so far (sweeps and Finish), in order.
  const std::vector<std::uint32_t>& SweepFrameIds() const { return sweep_frame_ids_; }

 private:
  void BuildLut();
  void AddLidar(ByteSpan packet, TimeNs host_stamp_ns, const std::string& what, std::vector<Scan>& sweeps);
  void AddColumn(ByteSpan packet, std::size_t column, const std::string& what);
  void AddImu(ByteSpan packet, TimeNs host_stamp_ns, const std::string& what, ImuSamples& imu);
  void AnchorClock(std::uint64_t sensor_ns, TimeNs host_stamp_ns, const std::string& what);
  std::optional<Scan> CloseSweep();

  OusterMetadata metadata_;
  OusterPacketFormat format_;
  const OusterFieldLayout* range_field_ = nullptr;
  const OusterFieldLayout* intensity_field_ = nullptr;
  std::vector<Eigen::Vector3f> direction_, offset_m_;  ///< row-major [row * columns_per_frame + m]

  std::optional<std::int64_t> sensor_to_host_ns_;
  std::optional<std::uint32_t> frame_id_, init_id_;
  Scan sweep_;
  std::vector<std::uint64_t> point_sensor_ns_;
  std::vector<std::uint32_t> sweep_frame_ids_;

  std::size_t lidar_packets_ = 0, imu_packets_ = 0, invalid_columns_ = 0, foreign_init_packets_ = 0,
              overfull_sweeps_ = 0;
};

}  // namespace pgff::loaders

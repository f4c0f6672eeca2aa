// Byte layout of Ouster lidar and IMU packets (Ouster Sensor Docs, "Sensor Data" / "Lidar Data Packet
// Format"; ouster-sdk parsing.cpp). Little-endian throughout.
//   LEGACY lidar packet: columns_per_packet x [16-byte column header (u64 timestamp ns, u16 measurement
//     id, u16 frame id, u32 encoder count), pixels x 12 bytes, u32 status (0xffffffff = valid)].
//   eUDP lidar packet: 32-byte packet header (standard: u16 packet type, u16 frame id, u24 init id, u40
//     serial, ...; FuSa: u8 packet type, u24 init id, u32 frame id, ..., u40 serial at byte 11), columns x
//     [12-byte column header (u64 timestamp ns, u16 measurement id, u16 status, bit 0 = valid), pixels x
//     profile bytes], 32-byte packet footer.
//   LEGACY IMU packet (48 bytes): u64 sys ts, u64 accel ts, u64 gyro ts, f32 accel xyz (g), f32 gyro xyz
//     (deg/s).
//   ACCEL32_GYRO32_NMEA IMU packet: 32-byte header, 100-byte NMEA block (u64 ts + sentence), N x 36-byte
//     measurements [u64 timestamp ns, u16 measurement id, u16 status (bit 0 = valid), f32 accel xyz
//     (m/s^2), f32 gyro xyz (rad/s)], 32-byte footer. The units are the ones the recorded
//     imu_zm_no_lidar.pcap shows: |accel| = 9.8 at rest and gyro steps of 0.001065 = (2000 deg/s / 2^15)
//     in rad/s.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bag/byte_span.h"
#include "packets/ouster_metadata.h"

namespace pgff::loaders {

enum class OusterField {
  kRange,
  kFlags,
  kReflectivity,
  kSignal,
  kNearIr,
  kRange2,
  kFlags2,
  kReflectivity2,
  kSignal2,
  kRaw32Word1,
  kRaw32Word2,
  kRaw32Word3,
  kRaw32Word4,
  kRaw32Word5,
};

/// A pixel field: bits [start_bit, start_bit + width) of the pixel, shifted left by `shift_left` (the
/// low-data-rate range counts 8 mm units). `storage_bytes` is the integer size the SDK gives it (what its
/// field arrays, and so its digests, hold).
struct OusterFieldLayout {
  OusterField field;
  const char* name;  ///< the SDK's ChanField name ("RANGE")
  int start_bit, width, shift_left, storage_bytes;
};

struct OusterColumnHeader {
  std::uint64_t timestamp_ns = 0;  ///< sensor clock (timestamp_mode)
  std::uint16_t measurement_id = 0;
  std::uint32_t status = 0;
  std::uint32_t encoder_count = 0;  ///< LEGACY only (0 otherwise)
  std::uint16_t frame_id = 0;       ///< LEGACY only (0 otherwise; the packet header has it)
  bool valid = false;
};

struct OusterImuMeasurement {
  std::uint64_t timestamp_ns = 0;  ///< sensor clock: LEGACY gyro read time, else the measurement's stamp
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
};

class OusterPacketFormat {
 public:
  explicit OusterPacketFormat(const OusterMetadata& metadata);

  std::size_t LidarPacketBytes() const { return lidar_packet_bytes_; }
  std::size_t ImuPacketBytes() const { return imu_packet_bytes_; }
  std::size_t ColumnsPerPacket() const { return columns_per_packet_; }
  std::size_t PixelsPerColumn() const { return pixels_per_column_; }
  const std::vector<OusterFieldLayout>& Fields() const { return *fields_; }
  const OusterFieldLayout* Find(OusterField field) const;

  /// The accessors below take a packet of exactly LidarPacketBytes() (CheckLidarPacket).
  void CheckLidarPacket(ByteSpan packet, const std::string& what) const;
  std::uint32_t FrameId(ByteSpan packet) const;
  std::uint32_t InitId(ByteSpan packet) const;  ///< 0 for LEGACY
  OusterColumnHeader Column(ByteSpan packet, std::size_t column) const;
  std::uint64_t Pixel(ByteSpan packet, std::size_t column, std::size_t row,
                      const OusterFieldLayout& field) const;

  /// The valid measurements of an IMU packet; throws InputError naming `what` and the expected size when
  /// the packet is not ImuPacketBytes() long.
  std::vector<OusterImuMeasurement> ParseImu(ByteSpan packet, const std::string& what) const;

 private:
  std::size_t ColumnOffset(std::size_t column) const;

  OusterLidarProfile profile_;
  OusterImuProfile imu_profile_;
  bool legacy_ = true, fusa_ = false;
  std::size_t pixels_per_column_ = 0, columns_per_packet_ = 0;
  std::size_t packet_header_bytes_ = 0, column_header_bytes_ = 16, pixel_bytes_ = 12;
  std::size_t column_bytes_ = 0, lidar_packet_bytes_ = 0, imu_packet_bytes_ = 48;
  std::size_t imu_measurements_ = 1;
  const std::vector<OusterFieldLayout>* fields_ = nullptr;
};

}  // namespace pgff::loaders

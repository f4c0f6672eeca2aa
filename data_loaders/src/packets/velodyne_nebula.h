// The point rules of tier4/nebula (Autoware's LiDAR driver) for the Velodyne legacy packets, so that
// VelodyneDecoder with VelodyneRules::kNebula reproduces nebula's cloud of a recording. Sources:
// nebula_decoders/src/nebula_decoders_velodyne/decoders/vlp16_decoder.cpp and vlp32_decoder.cpp (the
// latter also serves the HDL-32E and HDL-64E), velodyne_scan_decoder.hpp (the sweep cut), and
// nebula_common/src/velodyne/velodyne_calibration_decoder.cpp (the laser terms). nebula computes in
// float with float sin / cos tables of the 36000 azimuth steps; the same float arithmetic is kept here
// so the points agree to the last bits, not only to the geometry.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "packets/velodyne_calibration.h"
#include "packets/velodyne_decoder.h"
#include "packets/velodyne_packet.h"
#include "pgff/common/time.h"

namespace pgff::loaders {

/// One nebula point (NebulaPoint = PointXYZIRCAEDT) with its absolute stamp.
struct NebulaPoint {
  Eigen::Vector3f xyz_ros = Eigen::Vector3f::Zero();  ///< x at azimuth 0, y left, z up (metres)
  float intensity = 0.0f;
  std::uint8_t return_type = 0;
  std::uint16_t channel = 0;  ///< laser_ring
  float azimuth_rad = 0.0f;
  float elevation = 0.0f;  ///< sin of the laser's elevation (nebula's field holds the sine)
  float distance_m = 0.0f;
  TimeNs stamp_ns = 0;  ///< packet stamp + firing offset
};

/// A laser's calibration as nebula holds it: float fields, float sin / cos, ring by elevation.
struct NebulaLaser {
  float rot_correction_rad = 0.0f, dist_correction_m = 0.0f;
  float vert_offset_m = 0.0f, horiz_offset_m = 0.0f, focal_distance = 0.0f, focal_slope = 0.0f;
  float sin_vert = 0.0f, cos_vert = 1.0f;
  float min_intensity = 0.0f, max_intensity = 255.0f;
  std::uint16_t ring = 0;
};

/// nebula's unpack of one data packet: the points it adds to the current cloud.
class NebulaUnpacker {
 public:
  NebulaUnpacker(const VelodyneCalibration& calibration, VelodyneModel model,
                 const VelodyneDecoderOptions& options);

  /// Appends the packet's points; `packet_ns` is the packet's stamp (the VelodynePacket stamp). Returns
  /// whether a block passed the cloud angle check (nebula sets its scan stamp there).
  bool Unpack(const VelodyneDataPacket& packet, TimeNs packet_ns, std::vector<NebulaPoint>& points) const;

  /// The carry test of nebula's get_pointcloud: true for a trailing point that belongs to the next sweep.
  bool BelongsToNextSweep(float azimuth_rad) const;
  /// nebula's phase_ (scan_phase in 0.01 degree).
  std::uint32_t PhaseCentideg() const { return phase_centideg_; }

 private:
  struct BlockAzimuth {
    std::uint16_t azimuth = 0;
    float diff = 0.0f;
  };
  std::vector<BlockAzimuth> BlockAzimuths(const VelodyneDataPacket& packet, bool dual) const;
  bool BlockInCloud(std::uint16_t azimuth) const;
  bool PointInCloud(std::uint16_t azimuth) const;
  void UnpackVlp16Block(const VelodyneDataPacket& packet, int block, BlockAzimuth azimuth, TimeNs packet_ns,
                        std::vector<NebulaPoint>& points) const;
  void UnpackVlp32Block(const VelodyneDataPacket& packet, int block, BlockAzimuth azimuth, TimeNs packet_ns,
                        std::vector<NebulaPoint>& points) const;
  std::optional<float> RangedDistance(std::uint16_t raw, const NebulaLaser& laser) const;
  std::uint16_t CorrectedAzimuth(float azimuth_f, const NebulaLaser& laser) const;

  VelodyneModel model_;
  VelodyneDecoderOptions options_;
  float distance_resolution_m_ = 0.002f;
  std::vector<NebulaLaser> lasers_;
  std::vector<float> sin_rot_, cos_rot_, rotation_rad_;  // 36000 entries each, as nebula's tables
  std::uint32_t phase_centideg_ = 0;
};

/// nebula's decoder state between packets: the cloud being built, the points carried into the next
/// one, and the scan-cut bookkeeping (VelodyneScanDecoder::check_and_handle_scan_complete).
struct NebulaState {
  explicit NebulaState(NebulaUnpacker unpacker_in) : unpacker(std::move(unpacker_in)) {}

  NebulaUnpacker unpacker;
  std::vector<NebulaPoint> cloud, carry;
  std::optional<TimeNs> cloud_start_ns;  ///< nebula's scan_timestamp_
  TimeNs last_point_packet_ns = 0;       ///< nebula's last_block_timestamp_
  bool reset_pending = false;            ///< a cloud was emitted: the next packet starts the next one
  std::size_t processed_packets = 0;
  std::uint32_t prev_first_azimuth_phased = 0;
  std::vector<NebulaPointFields> fields;
};

}  // namespace pgff::loaders

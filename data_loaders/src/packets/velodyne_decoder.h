// SweepDecoder of the Velodyne legacy data packets (VLP-16, VLP-32C, HDL-32E, HDL-64E S2/S3) and of the
// HDL-32E position packets (its three gyro + accelerometer units as the IMU stream). By default points,
// frame splitting and the kept returns follow VeloView (so its test recordings' golden values hold) and
// per-point time follows the manuals' firing timing tables (velodyne_geometry.h); with
// VelodyneRules::kNebula they follow Autoware's nebula driver instead (velodyne_nebula.h).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "msgs/ros_messages.h"
#include "packets/sweep_decoder.h"
#include "packets/velodyne_calibration.h"
#include "packets/velodyne_packet.h"

namespace pgff::loaders {

/// Which returns of a dual-return packet to keep (single-return packets keep their one return):
/// kAll both (a second return equal in distance and intensity to the first is dropped, as VeloView does),
/// kStrongest the one with the higher reflectivity, kLast the farther one.
enum class VelodyneReturns { kAll, kStrongest, kLast };

/// Whose decoding rules to follow: VeloView's (the default) or those of tier4/nebula, Autoware's LiDAR
/// driver (nebula_decoders vlp16_decoder / vlp32_decoder, which also serves the HDL-32E and HDL-64E), so
/// a bag of raw packets decodes to the cloud nebula publishes for it.
enum class VelodyneRules { kVeloView, kNebula };

/// Where nebula ends a sweep.
enum class NebulaSweepCut {
  kScanPhase,  ///< at the packet that passes scan_phase (nebula's check_and_handle_scan_complete, 2024-)
  kPerMessage  ///< at the end of each VelodyneScan message (nebula's earlier ConvertScanToPointcloud)
};

/// nebula's VelodyneSensorConfiguration fields that shape the cloud (its defaults: scan_phase 0,
/// cloud angles 0..359, min_range 0.3 m, max_range 300 m; give the ranges in VelodyneDecoderOptions).
/// Not reproduced: nebula's two-point distance correction (applied only when a calibration YAML says
/// two_pt_correction_available: true; ours are read without that flag).
struct NebulaVelodyneOptions {
  NebulaSweepCut cut = NebulaSweepCut::kScanPhase;
  double scan_phase_deg = 0.0;
  /// Points are kept in [min, max] degrees of (corrected) azimuth; min > max keeps the wrapped sector
  /// [min, 360) + [0, max]; min == max keeps nothing (as nebula).
  int cloud_min_angle_deg = 0;
  int cloud_max_angle_deg = 359;
};

/// The nebula point fields (PointXYZIRCAEDT) a Scan has no place for, index-aligned with one sweep.
struct NebulaPointFields {
  std::vector<std::uint8_t> return_type;  ///< nebula ReturnType: 1 last, 3 strongest, 4-6, 9, 10 dual
  std::vector<float> azimuth_rad;         ///< nebula's azimuth: [0, 2 pi), clockwise from above
  std::vector<float> elevation;           ///< as nebula stores it: the sine of the laser's elevation
  std::vector<float> distance_m;
  std::vector<std::uint32_t> time_stamp_ns;  ///< nebula's uint32 field: ns after the sweep start
};

struct NebulaState;

struct VelodyneDecoderOptions {
  /// With kNebula, `nebula`, the ranges and `model` apply; `returns` and `per_channel_azimuth` do not
  /// (nebula keeps both returns and interpolates the VLP-16 per channel, the VLP-32 per laser).
  VelodyneRules rules = VelodyneRules::kVeloView;
  NebulaVelodyneOptions nebula;
  VelodyneReturns returns = VelodyneReturns::kAll;
  /// false (VeloView's legacy interpreter, whose output the recordings' golden values are): a block's
  /// azimuth for all its channels, interpolated only for the VLP-16's second firing sequence; true: each
  /// channel's azimuth interpolated by its firing time (VeloView's newer interpreter).
  bool per_channel_azimuth = false;
  /// Returns with raw distance 0 (no echo) are always dropped; then those outside [min, max] metres
  /// (nebula rules: outside (min, max)).
  double min_range_m = 0.0;
  double max_range_m = std::numeric_limits<double>::infinity();
  /// Forces the model (else: lower blocks -> HDL-64E, then the product id byte, then the laser count).
  VelodyneModel model = VelodyneModel::kUnknown;
};

class VelodyneDecoder : public SweepDecoder {
 public:
  /// Without a calibration the model's built-in table is used (chosen at the first data packet); an
  /// HDL-64E needs its calibration file (InputError at the first packet otherwise).
  VelodyneDecoder(std::optional<VelodyneCalibration> calibration, VelodyneDecoderOptions options);
  ~VelodyneDecoder() override;

  void AddPacket(PacketKind kind, ByteSpan payload, TimeNs host_stamp_ns, const std::string& what,
                 std::vector<Scan>& sweeps, ImuSamples& imu) override;
  std::optional<Scan> Finish() override;
  std::string Model() const override { return ModelName(model_); }
  std::string PointTimeNote() const override;
  std::vector<std::string> Warnings() const override;

  VelodyneModel ModelId() const { return model_; }
  bool HasImu() const { return model_ == VelodyneModel::kHdl32e; }
  std::size_t IgnoredPositionPackets() const { return ignored_position_packets_; }
  const VelodyneCalibration* Calibration() const { return calibration_ ? &*calibration_ : nullptr; }

  /// The end of one VelodyneScan message: with nebula rules and NebulaSweepCut::kPerMessage it ends the
  /// sweep (nebula's get_pointcloud after the message's packets); otherwise nothing.
  void EndOfScanMessage(std::vector<Scan>& sweeps);
  /// With nebula rules: the nebula-only fields of the sweeps emitted so far (one entry per sweep, in
  /// order), handed over and cleared. Scans from nebula rules carry nebula's x y z (ROS frame: x at
  /// azimuth 0, y to the left, z up), intensity, and channel (laser_ring: lasers by elevation) as ring.
  std::vector<NebulaPointFields> TakeNebulaFields();

 private:
  struct Sweep {
    Scan scan;
    std::vector<TimeNs> point_stamp_ns;
    TimeNs first_firing_ns = std::numeric_limits<TimeNs>::max();
    TimeNs last_firing_ns = std::numeric_limits<TimeNs>::min();
  };
  /// The blocks of a packet that belong to one firing.
  struct Firing {
    int first_block = 0;
    int blocks = 1;  ///< BlocksPerFiring
    int banks = 1;   ///< 2 for the HDL-64E (upper, lower)
    bool dual = false;
    int azimuth_step = 0;                            ///< PacketAzimuthStep, 0.01 degree per firing
    double first_time_us = 0.0, next_time_us = 1.0;  ///< channel 0 of this and of the next firing
  };

  void AddDataPacket(ByteSpan payload, TimeNs host_stamp_ns, const std::string& what,
                     std::vector<Scan>& sweeps);
  void AddPositionPacket(ByteSpan payload, TimeNs host_stamp_ns, const std::string& what, ImuSamples& imu);
  void SetUp(const VelodyneDataPacket& packet, const std::string& what);
  bool SplitsAt(int azimuth);
  void ProcessFiring(const VelodyneDataPacket& packet, const Firing& firing, TimeNs packet_ns);
  void AddReturn(const Firing& firing, const VelodyneBlock& block, int channel, double time_us,
                 TimeNs packet_ns);
  std::optional<int> ChosenReturn(const VelodyneDataPacket& packet, const Firing& firing, int bank,
                                  int channel) const;
  Scan CloseSweep();
  // Nebula rules (velodyne_nebula_sweep.cc).
  void AddNebulaPacket(const VelodyneDataPacket& packet, TimeNs packet_ns, std::vector<Scan>& sweeps);
  void ResetNebulaCloud(TimeNs packet_ns);
  void EmitNebulaSweep(bool carry_trailing, std::vector<Scan>& sweeps);
  std::optional<Scan> FinishNebula();

  std::optional<VelodyneCalibration> calibration_;
  VelodyneDecoderOptions options_;
  VelodyneModel model_ = VelodyneModel::kUnknown;
  VelodyneClock clock_;
  Sweep sweep_;
  // Frame splitting state (VeloView's FramingState): a split where the azimuth slope changes sign.
  std::optional<int> last_azimuth_;
  int last_slope_ = 0;
  std::size_t data_packets_ = 0, ignored_position_packets_ = 0, single_return_packets_ = 0;
  bool saw_dual_ = false;
  std::unique_ptr<NebulaState> nebula_;
};

/// Feeds the packets of one velodyne_msgs/VelodyneScan through `decoder` (each packet with its own stamp),
/// so a bag decodes like the pcap of the same recording, then tells a VelodyneDecoder the message ended
/// (EndOfScanMessage). `what` names the bag and message.
void DecodeVelodyneScan(const msgs::VelodyneScan& scan, SweepDecoder& decoder, const std::string& what,
                        std::vector<Scan>& sweeps, ImuSamples& imu);

}  // namespace pgff::loaders

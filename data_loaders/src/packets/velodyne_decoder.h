// SweepDecoder of the Velodyne legacy data packets (VLP-16, VLP-32C, HDL-32E, HDL-64E S2/S3) and of the
// HDL-32E position packets (its three gyro + accelerometer units as the IMU stream). Points, frame
// splitting and the kept returns follow VeloView (so its test recordings' golden values hold); per-point
// time follows the manuals' firing timing tables (velodyne_geometry.h).
#pragma once

#include <limits>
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

struct VelodyneDecoderOptions {
  VelodyneReturns returns = VelodyneReturns::kAll;
  /// false (VeloView's legacy interpreter, whose output the recordings' golden values are): a block's
  /// azimuth for all its channels, interpolated only for the VLP-16's second firing sequence; true: each
  /// channel's azimuth interpolated by its firing time (VeloView's newer interpreter).
  bool per_channel_azimuth = false;
  /// Returns with raw distance 0 (no echo) are always dropped; then those outside [min, max] metres.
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

  void AddDataPacket(ByteSpan payload, TimeNs host_stamp_ns, const std::string& what, std::vector<Scan>& sweeps);
  void AddPositionPacket(ByteSpan payload, TimeNs host_stamp_ns, const std::string& what, ImuSamples& imu);
  void SetUp(const VelodyneDataPacket& packet, const std::string& what);
  bool SplitsAt(int azimuth);
  void ProcessFiring(const VelodyneDataPacket& packet, const Firing& firing, TimeNs packet_ns);
  void AddReturn(const Firing& firing, const VelodyneBlock& block, int channel, double time_us,
                 TimeNs packet_ns);
  std::optional<int> ChosenReturn(const VelodyneDataPacket& packet, const Firing& firing, int bank,
                                  int channel) const;
  Scan CloseSweep();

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
};

/// Feeds the packets of one velodyne_msgs/VelodyneScan through `decoder` (each packet with its own stamp),
/// so a bag decodes like the pcap of the same recording. `what` names the bag and message.
void DecodeVelodyneScan(const msgs::VelodyneScan& scan, SweepDecoder& decoder, const std::string& what,
                        std::vector<Scan>& sweeps, ImuSamples& imu);

}  // namespace pgff::loaders

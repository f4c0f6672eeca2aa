// VelodyneDecoder (velodyne_decoder.h): the points of one return, the sweep bookkeeping, the position
// packets, and the VelodyneScan entry point.
#include <fmt/format.h>

#include <cmath>

#include "packets/velodyne_decoder.h"
#include "packets/velodyne_geometry.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

// The calibration entry and ring of a channel: the VLP-16 fires its 16 lasers twice per block.
int LaserIndex(VelodyneModel model, const VelodyneBlock& block, int channel) {
  if (model == VelodyneModel::kVlp16) return channel % 16;
  if (block.flag == kLowerBlockFlag) return channel + kVelodyneChannelsPerBlock;
  return channel;
}

}  // namespace

void VelodyneDecoder::AddReturn(const Firing& firing, const VelodyneBlock& block, int channel, double time_us,
                                TimeNs packet_ns) {
  const int laser = LaserIndex(model_, block, channel);
  const VelodyneLaserCalibration& calibration = calibration_->lasers[laser];
  const double distance_m = block.distance[channel] * calibration_->distance_resolution_m;
  const double corrected_m = distance_m + calibration.dist_correction_m;
  if (corrected_m < options_.min_range_m || corrected_m > options_.max_range_m) return;
  // The block carries one azimuth; a later firing's is interpolated by its firing time (VeloView).
  const int sequence_channel = model_ == VelodyneModel::kVlp16 ? channel / 16 * 16 : 0;
  const double azimuth_time_us =
      options_.per_channel_azimuth ? time_us : FiringTimeUs(model_, firing.first_block, sequence_channel, firing.dual);
  const double fraction = (azimuth_time_us - firing.first_time_us) / (firing.next_time_us - firing.first_time_us);
  const int adjusted = block.azimuth + RoundHalfAway(firing.azimuth_step * fraction);
  const int azimuth = (adjusted % kAzimuthUnitsPerTurn + kAzimuthUnitsPerTurn) % kAzimuthUnitsPerTurn;
  const Eigen::Vector3d point = VelodynePoint(distance_m, azimuth, calibration);
  Scan& scan = sweep_.scan;
  scan.points_lidar.push_back(point.cast<float>());
  scan.intensity.push_back(static_cast<float>(block.reflectivity[channel]));
  scan.ring.push_back(static_cast<std::uint16_t>(laser));
  sweep_.point_stamp_ns.push_back(packet_ns + std::llround(time_us * 1000.0));
}

Scan VelodyneDecoder::CloseSweep() {
  Scan scan = std::move(sweep_.scan);
  if (!sweep_.point_stamp_ns.empty()) {
    scan.start_stamp_ns = sweep_.first_firing_ns;
    scan.duration_s = NsToSeconds(sweep_.last_firing_ns - sweep_.first_firing_ns);
    scan.time_offset_s.reserve(sweep_.point_stamp_ns.size());
    for (TimeNs stamp : sweep_.point_stamp_ns)
      scan.time_offset_s.push_back(static_cast<float>(NsToSeconds(stamp - sweep_.first_firing_ns)));
  }
  sweep_ = Sweep{};
  return scan;
}

std::optional<Scan> VelodyneDecoder::Finish() {
  if (options_.rules == VelodyneRules::kNebula) return FinishNebula();
  Scan scan = CloseSweep();
  if (scan.Empty()) return std::nullopt;
  return scan;
}

void VelodyneDecoder::AddPositionPacket(ByteSpan payload, TimeNs host_stamp_ns, const std::string& what,
                                        ImuSamples& imu) {
  const Hdl32PositionReading reading = ParseVelodynePositionPacket(payload, what);
  VelodyneModel model = model_;
  if (model == VelodyneModel::kUnknown) model = options_.model;
  if (model == VelodyneModel::kUnknown && calibration_ && calibration_->NumLasers() == 16) model = VelodyneModel::kVlp16;
  // Only the HDL-32E has the gyros and accelerometers; the VLP position packets carry zeros there.
  const bool hdl32 = model == VelodyneModel::kHdl32e || (model == VelodyneModel::kUnknown && !reading.all_zero);
  if (!hdl32) {
    ++ignored_position_packets_;
    return;
  }
  ImuSample sample = ImuFromHdl32Position(reading);
  sample.stamp_ns = clock_.ToHost(reading.toh_us, host_stamp_ns);
  imu.push_back(sample);
}

std::string VelodyneDecoder::PointTimeNote() const {
  if (options_.rules == VelodyneRules::kNebula)
    return fmt::format("nebula's firing timing table, {}: each packet's stamp plus the firing offset, from the "
                       "cloud's first packet (or the packet its carried points came from)",
                       Model());
  return fmt::format(
      "Velodyne firing timing table, {}{}: each channel's firing time from the packet's top-of-hour "
      "microsecond stamp, put on the host clock by the offset at the first packet; offsets from the "
      "sweep's first firing",
      Model(), saw_dual_ ? " (dual-return timing)" : "");
}

std::vector<std::string> VelodyneDecoder::Warnings() const {
  std::vector<std::string> warnings;
  if (ignored_position_packets_ > 0)
    warnings.push_back(fmt::format("{} position packets ignored ({} has no IMU)", ignored_position_packets_, Model()));
  if (options_.returns != VelodyneReturns::kAll && single_return_packets_ > 0)
    warnings.push_back(fmt::format("{} single-return packets: the return selection applies to dual-return "
                                   "packets only; their one return was kept",
                                   single_return_packets_));
  if (clock_.Reanchors() > 0)
    warnings.push_back(fmt::format("the sensor clock jumped against the host clock {} times (> {} s); re-anchored",
                                   clock_.Reanchors(), NsToSeconds(VelodyneClock::kReanchorNs)));
  return warnings;
}

void DecodeVelodyneScan(const msgs::VelodyneScan& scan, SweepDecoder& decoder, const std::string& what,
                        std::vector<Scan>& sweeps, ImuSamples& imu) {
  for (std::size_t i = 0; i < scan.packets.size(); ++i) {
    const msgs::VelodynePacket& packet = scan.packets[i];
    decoder.AddPacket(PacketKind::kLidar, ByteSpan(packet.data.data(), packet.data.size()), packet.stamp_ns,
                      fmt::format("{}: packet {}", what, i), sweeps, imu);
  }
  if (auto* velodyne = dynamic_cast<VelodyneDecoder*>(&decoder)) velodyne->EndOfScanMessage(sweeps);
}

}  // namespace pgff::loaders

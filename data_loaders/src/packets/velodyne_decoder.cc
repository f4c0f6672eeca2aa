// VelodyneDecoder (velodyne_decoder.h): data packets to sweeps, HDL-32E position packets to IMU samples.
#include "packets/velodyne_decoder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "packets/velodyne_geometry.h"
#include "packets/velodyne_nebula.h"  // NebulaState, complete for the owning pointer
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

bool IsDualPacket(const VelodyneDataPacket& packet, VelodyneModel model) {
  if (model == VelodyneModel::kHdl64e) {
    // The HDL-64E says its return mode only in the rolling status bytes; in dual mode the four blocks
    // of a firing (upper, lower, upper, lower) share one azimuth, in single mode only two.
    return packet.blocks[0].azimuth == packet.blocks[2].azimuth &&
           packet.blocks[0].azimuth != packet.blocks[4].azimuth;
  }
  return packet.return_mode == static_cast<std::uint8_t>(VelodyneReturnMode::kDual) || packet.return_mode == 0x3B;
}

VelodyneModel ModelFromProductId(std::uint8_t product_id) {
  switch (product_id) {
    case kProductHdl32e: return VelodyneModel::kHdl32e;
    case kProductVlp16:
    case kProductPuckLite:
    case kProductPuckHiRes: return VelodyneModel::kVlp16;
    case kProductVlp32c: return VelodyneModel::kVlp32c;
    default: return VelodyneModel::kUnknown;
  }
}

std::size_t LasersOf(VelodyneModel model) {
  switch (model) {
    case VelodyneModel::kVlp16: return 16;
    case VelodyneModel::kHdl64e: return 64;
    default: return 32;
  }
}

}  // namespace

VelodyneDecoder::VelodyneDecoder(std::optional<VelodyneCalibration> calibration, VelodyneDecoderOptions options)
    : calibration_(std::move(calibration)), options_(options) {}

void VelodyneDecoder::AddPacket(PacketKind kind, ByteSpan payload, TimeNs host_stamp_ns, const std::string& what,
                                std::vector<Scan>& sweeps, ImuSamples& imu) {
  if (kind == PacketKind::kLidar) {
    AddDataPacket(payload, host_stamp_ns, what, sweeps);
  } else {
    AddPositionPacket(payload, host_stamp_ns, what, imu);
  }
}

void VelodyneDecoder::SetUp(const VelodyneDataPacket& packet, const std::string& what) {
  const bool has_lower = std::any_of(packet.blocks.begin(), packet.blocks.end(),
                                     [](const VelodyneBlock& b) { return b.flag == kLowerBlockFlag; });
  model_ = options_.model;
  if (model_ == VelodyneModel::kUnknown && has_lower) model_ = VelodyneModel::kHdl64e;
  // The calibration's laser count first (as VeloView): early VLP-16 firmware reports no product id.
  const std::size_t lasers = calibration_ ? calibration_->NumLasers() : 0;
  if (model_ == VelodyneModel::kUnknown && lasers == 16) model_ = VelodyneModel::kVlp16;
  if (model_ == VelodyneModel::kUnknown && lasers == 64) model_ = VelodyneModel::kHdl64e;
  if (model_ == VelodyneModel::kUnknown) model_ = ModelFromProductId(packet.product_id);
  if (model_ == VelodyneModel::kUnknown && lasers == 32) model_ = VelodyneModel::kHdl32e;  // old HDL-32E firmware
  if (model_ == VelodyneModel::kUnknown) {
    throw InputError(fmt::format("{}: unknown Velodyne product id 0x{:02X} (expected 0x21 HDL-32E, 0x22 VLP-16, "
                                 "0x28 VLP-32C, or FF DD blocks of an HDL-64E); give the calibration file",
                                 what, packet.product_id));
  }
  if (!calibration_) {
    if (packet.product_id == kProductPuckHiRes)
      throw InputError(fmt::format("{}: a Puck Hi-Res has its own elevation table; give its calibration file", what));
    calibration_ = DefaultVelodyneCalibration(model_);
  }
  if (calibration_->NumLasers() < LasersOf(model_)) {
    throw InputError(fmt::format("{}: the calibration {} has {} lasers, a {} needs {}", what, calibration_->source,
                                 calibration_->NumLasers(), ModelName(model_), LasersOf(model_)));
  }
}

bool VelodyneDecoder::SplitsAt(int azimuth) {
  if (!last_azimuth_) {
    last_azimuth_ = azimuth;
    return false;
  }
  const int slope = azimuth - *last_azimuth_;
  last_azimuth_ = azimuth;
  if (slope == 0) return false;
  if (last_slope_ == 0) {
    last_slope_ = slope;
    return false;
  }
  if ((slope > 0) == (last_slope_ > 0)) return false;
  last_slope_ = 0;  // the next slope starts the new sweep's direction
  return true;
}

void VelodyneDecoder::AddDataPacket(ByteSpan payload, TimeNs host_stamp_ns, const std::string& what,
                                    std::vector<Scan>& sweeps) {
  const VelodyneDataPacket packet = ParseVelodyneDataPacket(payload, what);
  if (model_ == VelodyneModel::kUnknown) SetUp(packet, what);
  for (int b = 0; b < kVelodyneBlocks; ++b) {
    if (packet.blocks[b].flag == kLowerBlockFlag && model_ != VelodyneModel::kHdl64e)
      throw InputError(fmt::format("{}: block {}: an HDL-64E lower block (FF DD) in a {} stream", what, b, Model()));
  }
  ++data_packets_;
  if (options_.rules == VelodyneRules::kNebula) {
    // nebula stamps points from the packet's own stamp (the VelodynePacket / capture time).
    AddNebulaPacket(packet, host_stamp_ns, sweeps);
    return;
  }
  Firing firing;
  firing.dual = IsDualPacket(packet, model_);
  saw_dual_ = saw_dual_ || firing.dual;
  single_return_packets_ += !firing.dual;
  firing.blocks = BlocksPerFiring(model_, firing.dual);
  firing.banks = model_ == VelodyneModel::kHdl64e ? 2 : 1;
  std::uint16_t azimuths[kVelodyneBlocks];
  for (int b = 0; b < kVelodyneBlocks; ++b) azimuths[b] = packet.blocks[b].azimuth;
  firing.azimuth_step = PacketAzimuthStep(azimuths, model_);
  const TimeNs packet_ns = clock_.ToHost(packet.toh_us, host_stamp_ns);
  for (int first = 0; first < kVelodyneBlocks; first += firing.blocks) {
    bool split = false;
    for (int b = first; b < first + firing.blocks; ++b) split = SplitsAt(packet.blocks[b].azimuth) || split;
    if (split) {
      Scan done = CloseSweep();
      if (!done.Empty()) sweeps.push_back(std::move(done));
    }
    firing.first_block = first;
    firing.first_time_us = FiringTimeUs(model_, first, 0, firing.dual);
    firing.next_time_us = FiringTimeUs(model_, first + firing.blocks, 0, firing.dual);
    ProcessFiring(packet, firing, packet_ns);
  }
}

std::optional<int> VelodyneDecoder::ChosenReturn(const VelodyneDataPacket& packet, const Firing& firing, int bank,
                                                 int channel) const {
  const int first = firing.first_block + bank, second = first + firing.banks;
  const VelodyneBlock &a = packet.blocks[first], &b = packet.blocks[second];
  if (a.distance[channel] == 0 && b.distance[channel] == 0) return std::nullopt;
  if (a.distance[channel] == 0) return second;
  if (b.distance[channel] == 0) return first;
  if (options_.returns == VelodyneReturns::kStrongest)
    return b.reflectivity[channel] > a.reflectivity[channel] ? second : first;
  return b.distance[channel] > a.distance[channel] ? second : first;
}

void VelodyneDecoder::ProcessFiring(const VelodyneDataPacket& packet, const Firing& firing, TimeNs packet_ns) {
  const bool choose = firing.dual && options_.returns != VelodyneReturns::kAll;
  for (int b = firing.first_block; b < firing.first_block + firing.blocks; ++b) {
    const bool second_return = (b - firing.first_block) >= firing.banks;
    for (int channel = 0; channel < kVelodyneChannelsPerBlock; ++channel) {
      const double time_us = FiringTimeUs(model_, b, channel, firing.dual);
      const TimeNs firing_ns = packet_ns + std::llround(time_us * 1000.0);
      sweep_.first_firing_ns = std::min(sweep_.first_firing_ns, firing_ns);
      sweep_.last_firing_ns = std::max(sweep_.last_firing_ns, firing_ns);
      int block = b;
      if (choose) {
        if (second_return) continue;
        const std::optional<int> chosen = ChosenReturn(packet, firing, b - firing.first_block, channel);
        if (!chosen) continue;
        block = *chosen;
      } else if (second_return) {
        const VelodyneBlock &first = packet.blocks[b - firing.banks], &second = packet.blocks[b];
        if (first.distance[channel] == second.distance[channel] &&
            first.reflectivity[channel] == second.reflectivity[channel])
          continue;  // the sensor repeats a single echo in both blocks
      }
      if (packet.blocks[block].distance[channel] == 0) continue;
      AddReturn(firing, packet.blocks[block], channel, time_us, packet_ns);
    }
  }
}

}  // namespace pgff::loaders

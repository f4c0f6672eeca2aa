// NebulaUnpacker (velodyne_nebula.h): the laser terms, the tables, the block azimuths and nebula's
// vlp16_decoder.cpp point rules. The float expressions keep nebula's operand order and types, since
// float rounding depends on both.
#include "packets/velodyne_nebula.h"

#include <cmath>
#include <limits>

namespace pgff::loaders {

namespace {

// nebula velodyne_scan_decoder.hpp constants.
constexpr float kVlp16BlockDurationUs = 110.592f;
constexpr float kVlp16DsrOffsetUs = 2.304f;
constexpr float kVlp16FiringOffsetUs = 55.296f;
constexpr std::uint8_t kModeStrongest = 55, kModeLast = 56, kModeDual = 57;

// nebula ReturnType (nebula_common.hpp).
enum NebulaReturnType : std::uint8_t {
  kUnknown = 0,
  kLast = 1,
  kStrongest = 3,
  kFirstWeak = 4,
  kLastWeak = 5,
  kIdentical = 6,
  kFirstStrongest = 9,
  kLastStrongest = 10
};

double FromDegrees(double degrees) {
  return degrees * M_PI / 180.0;
}

// velodyne_calibration_decoder.cpp: laser_ring = rank of the laser by elevation (strictly increasing
// angles; a laser tied with an earlier one keeps ring 0, as there).
void AssignRings(const VelodyneCalibration& calibration, std::vector<NebulaLaser>& lasers) {
  double next_angle = -std::numeric_limits<double>::infinity();
  const int count = static_cast<int>(lasers.size());
  for (int ring = 0; ring < count; ++ring) {
    double min_seen = std::numeric_limits<double>::infinity();
    int next_index = count;
    for (int j = 0; j < count; ++j) {
      const double angle = static_cast<float>(calibration.lasers[j].vert_correction_rad);
      if (next_angle < angle && angle < min_seen) {
        min_seen = angle;
        next_index = j;
      }
    }
    if (next_index < count) {
      lasers[next_index].ring = static_cast<std::uint16_t>(ring);
      next_angle = min_seen;
    }
  }
}

std::uint8_t DualReturnType(bool first, bool strongest) {
  if (first && strongest) return kFirstStrongest;
  if (!first && strongest) return kLastStrongest;
  if (first) return kFirstWeak;
  return kLastWeak;
}

std::uint8_t SingleReturnType(std::uint8_t mode) {
  if (mode == kModeStrongest) return kStrongest;
  if (mode == kModeLast) return kLast;
  return kUnknown;
}

// vlp16_decoder.cpp timing table. Its dual-return branch needs return_mode == ReturnMode::DUAL, which
// the parameter parser never yields for "Dual" (ReturnModeFromString gives DUAL_ONLY), so nebula always
// uses the single-return table: block x fires at 2x firing sequences even in dual-return packets.
float Vlp16OffsetS(int block, int channel) {
  const double sequence = block * 2 + channel / 16, firing = channel % 16;
  return static_cast<float>(55.296e-6 * sequence + 2.304e-6 * firing);
}

TimeNs StampNs(TimeNs packet_ns, float offset_s) {
  return packet_ns + std::llround(static_cast<double>(offset_s) * 1e9);
}

}  // namespace

NebulaUnpacker::NebulaUnpacker(const VelodyneCalibration& calibration, VelodyneModel model,
                               const VelodyneDecoderOptions& options)
    : model_(model),
      options_(options),
      distance_resolution_m_(static_cast<float>(calibration.distance_resolution_m)) {
  lasers_.resize(calibration.NumLasers());
  for (std::size_t i = 0; i < lasers_.size(); ++i) {
    const VelodyneLaserCalibration& in = calibration.lasers[i];
    NebulaLaser& laser = lasers_[i];
    laser.rot_correction_rad = static_cast<float>(in.rot_correction_rad);
    laser.dist_correction_m = static_cast<float>(in.dist_correction_m);
    laser.vert_offset_m = static_cast<float>(in.vert_offset_correction_m);
    laser.horiz_offset_m = static_cast<float>(in.horiz_offset_correction_m);
    laser.focal_distance = static_cast<float>(in.focal_distance_m);
    laser.focal_slope = static_cast<float>(in.focal_slope);
    const float vert = static_cast<float>(in.vert_correction_rad);
    laser.sin_vert = std::sin(vert);
    laser.cos_vert = std::cos(vert);
    laser.min_intensity = static_cast<float>(in.min_intensity);
    laser.max_intensity = static_cast<float>(in.max_intensity);
  }
  AssignRings(calibration, lasers_);
  sin_rot_.resize(kAzimuthUnitsPerTurn);
  cos_rot_.resize(kAzimuthUnitsPerTurn);
  rotation_rad_.resize(kAzimuthUnitsPerTurn);
  for (int i = 0; i < kAzimuthUnitsPerTurn; ++i) {
    const float rotation = static_cast<float>(FromDegrees(0.01 * i));
    rotation_rad_[i] = rotation;
    cos_rot_[i] = std::cos(rotation);
    sin_rot_[i] = std::sin(rotation);
  }
  phase_centideg_ = static_cast<std::uint16_t>(std::round(options_.nebula.scan_phase_deg * 100));
}

// Block b's azimuth and the advance used to interpolate its channels. As in nebula, after block 0 the
// azimuth is the one read for the previous block's difference, i.e. in dual mode an odd block (second
// return) takes the next firing's azimuth with a zero difference.
std::vector<NebulaUnpacker::BlockAzimuth> NebulaUnpacker::BlockAzimuths(const VelodyneDataPacket& packet,
                                                                        bool dual) const {
  const int step = 1 + dual;
  const int zero_block = kVelodyneBlocks - (model_ == VelodyneModel::kVlp16 ? 1 : 4) * dual - 1;
  std::vector<BlockAzimuth> out(kVelodyneBlocks);
  float last_diff = 0.0f;
  std::uint16_t next = 0;
  for (int b = 0; b < kVelodyneBlocks; ++b) {
    out[b].azimuth = b == 0 ? packet.blocks[0].azimuth : next;
    if (b < kVelodyneBlocks - step) {
      next = packet.blocks[b + step].azimuth;
      out[b].diff = static_cast<float>((kAzimuthUnitsPerTurn + next - out[b].azimuth) % kAzimuthUnitsPerTurn);
      last_diff = out[b].diff;
    } else {
      out[b].diff = b == zero_block ? 0.0f : last_diff;
    }
  }
  return out;
}

bool NebulaUnpacker::BlockInCloud(std::uint16_t azimuth) const {
  const int min = options_.nebula.cloud_min_angle_deg * 100, max = options_.nebula.cloud_max_angle_deg * 100;
  if (model_ == VelodyneModel::kVlp16) return (min < max && azimuth >= min && azimuth <= max) || min > max;
  return (azimuth >= min && azimuth <= max && min < max) || (min > max && (azimuth <= max || azimuth >= min));
}

bool NebulaUnpacker::PointInCloud(std::uint16_t azimuth) const {
  const int min = options_.nebula.cloud_min_angle_deg * 100, max = options_.nebula.cloud_max_angle_deg * 100;
  return (azimuth >= min && azimuth <= max && min < max) || (min > max && (azimuth <= max || azimuth >= min));
}

std::optional<float> NebulaUnpacker::RangedDistance(std::uint16_t raw, const NebulaLaser& laser) const {
  float distance = raw * distance_resolution_m_;
  if (distance > 1e-6) distance += laser.dist_correction_m;
  if (distance > options_.min_range_m && distance < options_.max_range_m) return distance;
  return std::nullopt;
}

std::uint16_t NebulaUnpacker::CorrectedAzimuth(float azimuth_f, const NebulaLaser& laser) const {
  float corrected = static_cast<float>(azimuth_f - laser.rot_correction_rad * 180.0 / M_PI * 100);
  if (corrected < 0.0f) corrected += 36000.0f;
  // Only a calibration with a rot_correction beyond a turn gets here; nebula's cast would be undefined.
  if (!std::isfinite(corrected)) return 0;
  if (corrected < 0.0f || corrected >= 65535.0f)
    corrected = std::fmod(std::fmod(corrected, 36000.0f) + 36000.0f, 36000.0f);
  return static_cast<std::uint16_t>(static_cast<std::uint16_t>(std::round(corrected)) % kAzimuthUnitsPerTurn);
}

bool NebulaUnpacker::Unpack(const VelodyneDataPacket& packet, TimeNs packet_ns,
                            std::vector<NebulaPoint>& points) const {
  const bool dual = packet.return_mode == kModeDual;
  const std::vector<BlockAzimuth> azimuths = BlockAzimuths(packet, dual);
  bool stamped = model_ != VelodyneModel::kVlp16;  // vlp32_decoder stamps before its angle check
  for (int b = 0; b < kVelodyneBlocks; ++b) {
    if (model_ == VelodyneModel::kVlp16) {
      if (!BlockInCloud(azimuths[b].azimuth)) continue;
      stamped = true;
      UnpackVlp16Block(packet, b, azimuths[b], packet_ns, points);
    } else {
      UnpackVlp32Block(packet, b, azimuths[b], packet_ns, points);
    }
  }
  return stamped;
}

void NebulaUnpacker::UnpackVlp16Block(const VelodyneDataPacket& packet, int b, BlockAzimuth azimuth,
                                      TimeNs packet_ns, std::vector<NebulaPoint>& points) const {
  const bool dual = packet.return_mode == kModeDual;
  const VelodyneBlock& block = packet.blocks[b];
  const VelodyneBlock& other_block = packet.blocks[b % 2 ? b - 1 : b + 1];
  for (int firing = 0; firing < 2; ++firing) {
    for (int dsr = 0; dsr < 16; ++dsr) {
      const int k = firing * 16 + dsr;
      const std::uint16_t current = block.distance[k], other = dual ? other_block.distance[k] : 0;
      if (current == 0 || (dual && b % 2 && other == current)) continue;
      const NebulaLaser& laser = lasers_[dsr];
      const std::optional<float> distance = RangedDistance(current, laser);
      if (!distance) continue;
      const float azimuth_f =
          azimuth.azimuth + (azimuth.diff * ((dsr * kVlp16DsrOffsetUs) + (firing * kVlp16FiringOffsetUs)) /
                             kVlp16BlockDurationUs);
      const std::uint16_t corrected = CorrectedAzimuth(azimuth_f, laser);
      if (!PointInCloud(corrected)) continue;
      NebulaPoint point;
      const float xy = *distance * laser.cos_vert;
      point.xyz_ros = {xy * cos_rot_[corrected], -(xy * sin_rot_[corrected]), *distance * laser.sin_vert};
      const std::uint8_t intensity = block.reflectivity[k], other_intensity = other_block.reflectivity[k];
      point.intensity = intensity;
      if (packet.return_mode != kModeDual) {
        point.return_type = SingleReturnType(packet.return_mode);
      } else if (other == 0 || other == current) {
        point.return_type = kIdentical;
      } else {
        const bool first = current > other;  // vlp16_decoder's naming: the farther return is "first"
        point.return_type =
            DualReturnType(first, other_intensity == intensity ? !first : intensity > other_intensity);
      }
      point.channel = laser.ring;
      point.azimuth_rad = rotation_rad_[corrected];
      point.elevation = laser.sin_vert;
      point.distance_m = *distance;
      point.stamp_ns = StampNs(packet_ns, Vlp16OffsetS(b, k));
      points.push_back(point);
    }
  }
}

}  // namespace pgff::loaders

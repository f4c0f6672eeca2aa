// NebulaUnpacker (velodyne_nebula.h): nebula's vlp32_decoder.cpp point rules (VLP-32C, and the HDL-32E /
// HDL-64E, which nebula decodes with the same code), and the carry test of get_pointcloud.
#include <cmath>

#include "packets/velodyne_nebula.h"

namespace pgff::loaders {

namespace {

constexpr float kVlp32ChannelDurationUs = 2.304f;
constexpr float kVlp32SequenceDurationUs = 55.296f;
constexpr std::uint8_t kModeStrongest = 55, kModeLast = 56, kModeDual = 57;

// vlp32_decoder.cpp's timing table: 55.296 us per block (per two blocks in dual mode), lasers fire in
// pairs 2.304 us apart.
float Vlp32OffsetS(int block, int channel, bool dual) {
  const double sequence = dual ? block / 2 : block, pair = channel / 2;
  return static_cast<float>(55.296e-6 * sequence + 2.304e-6 * pair);
}

// vlp32_decoder.cpp: the VeloView geometry with the laser's offsets (two-point distance correction:
// not applied, see NebulaVelodyneOptions), then the ROS frame x = velodyne y, y = -velodyne x.
Eigen::Vector3f Vlp32Point(float distance, float sin_rot, float cos_rot, const NebulaLaser& laser) {
  const float xy = distance * laser.cos_vert - laser.vert_offset_m * laser.sin_vert;
  const float x = xy * sin_rot - laser.horiz_offset_m * cos_rot;
  const float y = xy * cos_rot + laser.horiz_offset_m * sin_rot;
  const float z = distance * laser.sin_vert + laser.vert_offset_m * laser.cos_vert;
  return {y, -x, z};
}

// vlp32_decoder.cpp's focal-distance intensity correction, then the laser's clamp.
std::uint8_t CorrectedIntensity(std::uint8_t raw_intensity, std::uint16_t raw_distance,
                                const NebulaLaser& laser) {
  std::uint8_t intensity = raw_intensity;
  const float focal_offset = 256 * (1 - laser.focal_distance / 13100) * (1 - laser.focal_distance / 13100);
  const float sqr =
      (1 - static_cast<float>(raw_distance) / 65535) * (1 - static_cast<float>(raw_distance) / 65535);
  intensity += laser.focal_slope * (std::abs(focal_offset - 256 * sqr));
  intensity = (intensity < laser.min_intensity) ? laser.min_intensity : intensity;
  intensity = (intensity > laser.max_intensity) ? laser.max_intensity : intensity;
  return intensity;
}

std::uint8_t Vlp32ReturnType(std::uint8_t mode, std::uint16_t current, std::uint16_t other, float intensity,
                             float other_intensity) {
  if (mode == kModeStrongest) return 3;
  if (mode == kModeLast) return 1;
  if (mode != kModeDual) return 0;
  if (other == 0 || other == current) return 6;
  const bool first = !(other < current);
  bool strongest = other_intensity < intensity;
  if (other_intensity == intensity) strongest = !first;
  if (first) return strongest ? 9 : 4;
  return strongest ? 10 : 5;
}

}  // namespace

void NebulaUnpacker::UnpackVlp32Block(const VelodyneDataPacket& packet, int b, BlockAzimuth azimuth,
                                      TimeNs packet_ns, std::vector<NebulaPoint>& points) const {
  const bool dual = packet.return_mode == kModeDual;
  const VelodyneBlock& block = packet.blocks[b];
  const VelodyneBlock& other_block = packet.blocks[b % 2 ? b - 1 : b + 1];
  const int bank_origin = block.flag == kLowerBlockFlag ? 32 : 0;
  for (int j = 0; j < kVelodyneChannelsPerBlock; ++j) {
    const std::size_t laser_id = static_cast<std::size_t>(j + bank_origin);
    if (laser_id >= lasers_.size()) continue;
    const NebulaLaser& laser = lasers_[laser_id];
    const std::uint16_t current = block.distance[j], other = dual ? other_block.distance[j] : 0;
    if (current == 0 || (dual && b % 2 && other == current)) continue;
    const std::optional<float> distance = RangedDistance(current, laser);
    if (!distance || !BlockInCloud(block.azimuth)) continue;  // vlp32 checks the block's raw azimuth
    const float azimuth_f =
        azimuth.azimuth + (azimuth.diff * kVlp32ChannelDurationUs / kVlp32SequenceDurationUs * j);
    const std::uint16_t corrected = CorrectedAzimuth(azimuth_f, laser);
    NebulaPoint point;
    point.xyz_ros = Vlp32Point(*distance, sin_rot_[corrected], cos_rot_[corrected], laser);
    const std::uint8_t intensity = CorrectedIntensity(block.reflectivity[j], current, laser);
    point.intensity = intensity;
    point.return_type =
        Vlp32ReturnType(packet.return_mode, current, other, intensity, other_block.reflectivity[j]);
    point.channel = laser.ring;
    point.azimuth_rad = rotation_rad_[block.azimuth % kAzimuthUnitsPerTurn];  // nebula: the block's azimuth
    point.elevation = laser.sin_vert;
    point.distance_m = *distance;
    point.stamp_ns = packet_ns + std::llround(static_cast<double>(Vlp32OffsetS(b, j, dual)) * 1e9);
    points.push_back(point);
  }
}

bool NebulaUnpacker::BelongsToNextSweep(float azimuth_rad) const {
  const double phase_rad = options_.nebula.scan_phase_deg * M_PI / 180.0;
  const double phase_diff = 2 * M_PI + azimuth_rad - phase_rad;
  // vlp32_decoder's test as written (no wrap: true only for a phase past 270 degrees).
  if (model_ != VelodyneModel::kVlp16) return phase_diff < M_PI_2;
  // vlp16_decoder: the points within a quarter turn past the phase. nebula's current code truncates
  // the difference to whole degrees before comparing with pi/2, which carries only [0, 2) degrees; the
  // expected cloud of the nebula VLP-16 test bag carries 0.30..2.28 degrees, so the cloud was made with
  // the quarter-turn window this implements.
  return std::fmod(phase_diff, 2 * M_PI) < M_PI_2;
}

}  // namespace pgff::loaders

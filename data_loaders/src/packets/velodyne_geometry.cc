// Timing tables and geometry of velodyne_geometry.h.
#include "packets/velodyne_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pgff::loaders {

namespace {

constexpr double kCentidegToRad = M_PI / 18000.0;

// HDL-64E S3 manual, appendix D: offsets of the four lasers of a group, and the group period (the last
// value), single and dual return mode, microseconds.
constexpr std::array<double, 4> kHdl64GroupSingleUs = {2.34, 3.54, 4.74, 6.0};
constexpr std::array<double, 4> kHdl64GroupDualUs = {3.5, 4.7, 5.9, 7.2};

double Hdl64FiringTimeUs(int block, int channel, bool dual) {
  const int reversed_block = kVelodyneBlocks - block - 1;
  const int reversed_channel = 31 - channel;
  const std::array<double, 4>& group = dual ? kHdl64GroupDualUs : kHdl64GroupSingleUs;
  const double firing = dual ? std::floor(reversed_block / 4.0) * 57.6 : std::floor(reversed_block / 2.0) * 48.0;
  return -(firing + group[reversed_channel % 4] + (reversed_channel / 4) * group[3]);
}

}  // namespace

double FiringTimeUs(VelodyneModel model, int block, int channel, bool dual) {
  const int sequence = dual ? block / 2 : block;
  switch (model) {
    case VelodyneModel::kVlp16: return sequence * 110.592 + (channel / 16) * 55.296 + (channel % 16) * 2.304;
    case VelodyneModel::kVlp32c: return sequence * 55.296 + (channel / 2) * 2.304;
    case VelodyneModel::kHdl32e: return sequence * 46.08 + channel * 1.152;
    case VelodyneModel::kHdl64e: return Hdl64FiringTimeUs(block, channel, dual);
    case VelodyneModel::kUnknown: break;
  }
  return 0.0;
}

int BlocksPerFiring(VelodyneModel model, bool dual) {
  const int banks = model == VelodyneModel::kHdl64e ? 2 : 1;
  return banks * (dual ? 2 : 1);
}

int PacketAzimuthStep(const std::uint16_t (&azimuth)[12], VelodyneModel model) {
  std::array<int, 11> diffs{};
  for (int i = 0; i < 11; ++i) {
    const int half_turn = kAzimuthUnitsPerTurn / 2;
    diffs[i] = (kAzimuthUnitsPerTurn + half_turn + azimuth[i + 1] - azimuth[i]) % kAzimuthUnitsPerTurn - half_turn;
  }
  std::sort(diffs.begin(), diffs.end());
  return model == VelodyneModel::kHdl64e ? diffs[10] : diffs[6];
}

Eigen::Vector3d VelodynePoint(double distance_m, int azimuth_centideg, const VelodyneLaserCalibration& laser) {
  const double azimuth_rad = azimuth_centideg * kCentidegToRad - laser.rot_correction_rad;
  const double sin_a = std::sin(azimuth_rad), cos_a = std::cos(azimuth_rad);
  const double sin_e = std::sin(laser.vert_correction_rad), cos_e = std::cos(laser.vert_correction_rad);
  const double d = distance_m + laser.dist_correction_m;
  const double xy = d * cos_e - laser.vert_offset_correction_m * sin_e;
  const double h = laser.horiz_offset_correction_m;
  return {xy * sin_a - h * cos_a, xy * cos_a + h * sin_a, d * sin_e + laser.vert_offset_correction_m};
}

}  // namespace pgff::loaders

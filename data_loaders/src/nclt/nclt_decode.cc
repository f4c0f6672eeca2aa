// NCLT binary formats and frame conventions (nclt.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <system_error>

#include "common/binary_io.h"
#include "pgff/common/error.h"
#include "pgff/lie/so3.h"
#include "pgff/loaders/nclt.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// One 8-byte NCLT hit: uint16 x y z, uint8 intensity, uint8 laser id.
void DecodeHit(const char* p, Eigen::Vector3f& point, std::uint8_t& intensity, std::uint8_t& laser) {
  point = Eigen::Vector3f(static_cast<float>(NcltDecode(LoadLittleEndian<std::uint16_t>(p))),
                          static_cast<float>(NcltDecode(LoadLittleEndian<std::uint16_t>(p + 2))),
                          static_cast<float>(NcltDecode(LoadLittleEndian<std::uint16_t>(p + 4))));
  intensity = static_cast<std::uint8_t>(p[6]);
  laser = static_cast<std::uint8_t>(p[7]);
}

}  // namespace

std::uint16_t NcltEncode(double metres) {
  const double raw = std::round((metres - kNcltOffsetM) / kNcltScaleM);
  if (!(raw >= 0.0 && raw <= 65535.0)) {
    throw InputError(
        fmt::format("NCLT coordinate {} m is outside the encodable range [-100, 227.675] m", metres));
  }
  return static_cast<std::uint16_t>(raw);
}

Scan ReadNcltSyncScan(const fs::path& path) {
  const std::vector<char> bytes = ReadFileBytes(path);
  CheckWholeRecords(path, bytes.size(), kNcltPointBytes, "uint16 x y z, uint8 intensity, uint8 laser id");
  const std::size_t n = bytes.size() / kNcltPointBytes;
  Scan scan;
  scan.points_lidar.resize(n);
  scan.intensity.resize(n);
  scan.ring.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t intensity = 0, laser = 0;
    DecodeHit(bytes.data() + i * kNcltPointBytes, scan.points_lidar[i], intensity, laser);
    scan.intensity[i] = intensity;
    scan.ring[i] = laser;
  }
  return scan;
}

Eigen::Matrix3d NcltFlip() {
  return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
}

Eigen::Isometry3d NcltToPgff(const Eigen::Isometry3d& T_nclt) {
  Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
  F.linear() = NcltFlip();
  return F * T_nclt * F;
}

Eigen::Isometry3d SscToIsometry(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = lie::RotationFromRollPitchYaw(roll, pitch, yaw);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

Eigen::Isometry3d NcltBodyVelodyne() {
  return SscToIsometry(0.002, -0.004, -0.957, 0.807 * kDegToRad, 0.166 * kDegToRad, -90.703 * kDegToRad);
}

Eigen::Isometry3d NcltBodyMs25() {
  return SscToIsometry(-0.11, -0.18, -0.71, 0.0, 0.0, 0.0);
}

Eigen::Isometry3d NcltImuLidar() {
  return NcltToPgff(NcltBodyMs25().inverse() * NcltBodyVelodyne());
}

NcltHitsReader::NcltHitsReader(const fs::path& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw InputError(fmt::format("{}: cannot open", path_.string()));
  std::error_code error;
  file_size_ = fs::file_size(path_, error);
  if (error) throw InputError(fmt::format("{}: cannot read its size: {}", path_.string(), error.message()));
}

bool NcltHitsReader::Next(NcltHitsPacket& packet) {
  char header[kNcltPacketHeaderBytes];
  in_.read(header, sizeof header);
  if (in_.gcount() == 0) return false;
  const auto fail = [&](const std::string& what) {
    throw InputError(fmt::format("{}: packet {} at byte {}: {}", path_.string(), packets_, offset_, what));
  };
  if (in_.gcount() != static_cast<std::streamsize>(sizeof header))
    fail("truncated header (expected 24 bytes)");
  for (int i = 0; i < 4; ++i) {
    if (LoadLittleEndian<std::uint16_t>(header + 2 * i) != kNcltHitsMagic)
      fail("expected the magic 4 x uint16 44444");
  }
  const auto num_hits = LoadLittleEndian<std::uint32_t>(header + 8);
  packet.utime_us = LoadLittleEndian<std::uint64_t>(header + 12);
  const std::uint64_t bytes_left = file_size_ - std::min<std::uint64_t>(file_size_, offset_ + sizeof header);
  if (std::uint64_t{num_hits} * kNcltPointBytes > bytes_left)
    fail(fmt::format("truncated: {} hits announced, {} bytes present", num_hits, bytes_left));
  std::vector<char> hits(static_cast<std::size_t>(num_hits) * kNcltPointBytes);
  in_.read(hits.data(), static_cast<std::streamsize>(hits.size()));
  if (in_.gcount() != static_cast<std::streamsize>(hits.size())) {
    fail(fmt::format("truncated: {} hits announced, {} bytes present", num_hits, in_.gcount()));
  }
  packet.points.resize(num_hits);
  packet.intensity.resize(num_hits);
  packet.laser.resize(num_hits);
  for (std::size_t i = 0; i < num_hits; ++i) {
    DecodeHit(hits.data() + i * kNcltPointBytes, packet.points[i], packet.intensity[i], packet.laser[i]);
  }
  offset_ += sizeof header + hits.size();
  ++packets_;
  return true;
}

}  // namespace pgff::loaders

// Ouster packet layouts (ouster_packet.h). The field tables follow ouster-sdk parsing.cpp as of SDK 0.3
// (the version that wrote the shared *_digest.json files, which these tables reproduce) for the profiles
// it had, and the newer SDK's bit tables for the others.
#include "packets/ouster_packet.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>

#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

using F = OusterField;

constexpr double kStandardGravityMps2 = 9.80665;
constexpr std::size_t kEudpHeaderBytes = 32, kEudpFooterBytes = 32;
constexpr std::size_t kNmeaBlockBytes = 100, kImuMeasurementBytes = 36, kLegacyImuBytes = 48;
constexpr std::uint32_t kLegacyValidStatus = 0xffffffffu;

// {field, name, start_bit, width, shift_left, storage_bytes}
const std::vector<OusterFieldLayout> kLegacyFields = {
    {F::kRange, "RANGE", 0, 20, 0, 4},
    {F::kFlags, "FLAGS", 28, 4, 0, 1},
    {F::kReflectivity, "REFLECTIVITY", 32, 8, 0, 1},  // SDK 0.3 kept the low byte (fw 2.0 sends 16 bits)
    {F::kSignal, "SIGNAL", 48, 16, 0, 2},
    {F::kNearIr, "NEAR_IR", 64, 16, 0, 2},
    {F::kRaw32Word1, "RAW32_WORD1", 0, 32, 0, 4},
    {F::kRaw32Word2, "RAW32_WORD2", 32, 32, 0, 4},
    {F::kRaw32Word3, "RAW32_WORD3", 64, 32, 0, 4},
};
const std::vector<OusterFieldLayout> kSingleFields = {
    {F::kRange, "RANGE", 0, 19, 0, 4},
    {F::kFlags, "FLAGS", 19, 5, 0, 1},
    {F::kReflectivity, "REFLECTIVITY", 32, 8, 0, 1},
    {F::kSignal, "SIGNAL", 48, 16, 0, 2},
    {F::kNearIr, "NEAR_IR", 64, 16, 0, 2},
    {F::kRaw32Word1, "RAW32_WORD1", 0, 32, 0, 4},
    {F::kRaw32Word2, "RAW32_WORD2", 32, 32, 0, 4},
    {F::kRaw32Word3, "RAW32_WORD3", 64, 32, 0, 4},
};
const std::vector<OusterFieldLayout> kDualFields = {
    {F::kRange, "RANGE", 0, 19, 0, 4},
    {F::kFlags, "FLAGS", 19, 5, 0, 1},
    {F::kReflectivity, "REFLECTIVITY", 24, 8, 0, 1},
    {F::kRange2, "RANGE2", 32, 19, 0, 4},
    {F::kFlags2, "FLAGS2", 51, 5, 0, 1},
    {F::kReflectivity2, "REFLECTIVITY2", 56, 8, 0, 1},
    {F::kSignal, "SIGNAL", 64, 16, 0, 2},
    {F::kSignal2, "SIGNAL2", 80, 16, 0, 2},
    {F::kNearIr, "NEAR_IR", 96, 16, 0, 2},
    {F::kRaw32Word1, "RAW32_WORD1", 0, 32, 0, 4},
    {F::kRaw32Word2, "RAW32_WORD2", 32, 32, 0, 4},
    {F::kRaw32Word3, "RAW32_WORD3", 64, 32, 0, 4},
    {F::kRaw32Word4, "RAW32_WORD4", 96, 32, 0, 4},
};
const std::vector<OusterFieldLayout> kFiveWordFields = [] {
  std::vector<OusterFieldLayout> fields = kDualFields;
  fields.push_back({F::kRaw32Word5, "RAW32_WORD5", 128, 32, 0, 4});
  return fields;
}();
// Low data rate: 15-bit range in 8 mm units, NIR in 16-count units.
const std::vector<OusterFieldLayout> kLowRateFields = {
    {F::kRange, "RANGE", 0, 15, 3, 4},
    {F::kFlags, "FLAGS", 15, 1, 0, 1},
    {F::kReflectivity, "REFLECTIVITY", 16, 8, 0, 1},
    {F::kNearIr, "NEAR_IR", 24, 8, 4, 2},
    {F::kRaw32Word1, "RAW32_WORD1", 0, 32, 0, 4},
};
const std::vector<OusterFieldLayout> kLowRateDualFields = {
    {F::kRange, "RANGE", 0, 15, 3, 4},
    {F::kFlags, "FLAGS", 15, 1, 0, 1},
    {F::kReflectivity, "REFLECTIVITY", 16, 8, 0, 1},
    {F::kNearIr, "NEAR_IR", 24, 8, 4, 2},
    {F::kRange2, "RANGE2", 32, 15, 3, 4},
    {F::kFlags2, "FLAGS2", 47, 1, 0, 1},
    {F::kReflectivity2, "REFLECTIVITY2", 48, 8, 0, 1},
    {F::kRaw32Word1, "RAW32_WORD1", 0, 32, 0, 4},
    {F::kRaw32Word2, "RAW32_WORD2", 32, 32, 0, 4},
};
const std::vector<OusterFieldLayout> kLowRateZoneFields = {
    {F::kRange, "RANGE", 0, 15, 3, 4},
    {F::kFlags, "FLAGS", 15, 1, 0, 1},
    {F::kReflectivity, "REFLECTIVITY", 16, 8, 0, 1},
    {F::kNearIr, "NEAR_IR", 24, 8, 4, 2},
    {F::kRaw32Word1, "RAW32_WORD1", 0, 32, 0, 4},
    {F::kRaw32Word2, "RAW32_WORD2", 32, 32, 0, 4},
};
const std::vector<OusterFieldLayout> kNoFields = {};

struct ProfileLayout {
  const std::vector<OusterFieldLayout>* fields;
  std::size_t pixel_bytes;
};

ProfileLayout LayoutOf(OusterLidarProfile profile) {
  switch (profile) {
    case OusterLidarProfile::kLegacy:
      return {&kLegacyFields, 12};
    case OusterLidarProfile::kRng19Rfl8Sig16Nir16:
      return {&kSingleFields, 12};
    case OusterLidarProfile::kRng19Rfl8Sig16Nir16Zone16:
      return {&kSingleFields, 12};
    case OusterLidarProfile::kRng19Rfl8Sig16Nir16Dual:
      return {&kDualFields, 16};
    case OusterLidarProfile::kFiveWordPixel:
      return {&kFiveWordFields, 20};
    case OusterLidarProfile::kRng15Rfl8Nir8:
      return {&kLowRateFields, 4};
    case OusterLidarProfile::kRng15Rfl8Nir8Dual:
      return {&kLowRateDualFields, 8};
    case OusterLidarProfile::kFusaRng15Rfl8Nir8Dual:
      return {&kLowRateDualFields, 8};
    case OusterLidarProfile::kRng15Rfl8Nir8Zone16:
      return {&kLowRateZoneFields, 8};
    case OusterLidarProfile::kOff:
      return {&kNoFields, 0};
  }
  return {&kNoFields, 0};
}

template <typename T>
T Load(ByteSpan bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

}  // namespace

OusterPacketFormat::OusterPacketFormat(const OusterMetadata& metadata)
    : profile_(metadata.lidar_profile), imu_profile_(metadata.imu_profile) {
  legacy_ = profile_ == OusterLidarProfile::kLegacy;
  fusa_ = !legacy_ && metadata.header_type == OusterHeaderType::kFusa;
  const ProfileLayout layout = LayoutOf(profile_);
  fields_ = layout.fields;
  pixel_bytes_ = layout.pixel_bytes;
  pixels_per_column_ = static_cast<std::size_t>(metadata.pixels_per_column);
  columns_per_packet_ = static_cast<std::size_t>(metadata.columns_per_packet);
  packet_header_bytes_ = legacy_ ? 0 : kEudpHeaderBytes;
  column_header_bytes_ = legacy_ ? 16 : 12;
  const std::size_t column_footer = legacy_ ? 4 : 0;
  column_bytes_ = column_header_bytes_ + pixels_per_column_ * pixel_bytes_ + column_footer;
  lidar_packet_bytes_ =
      packet_header_bytes_ + columns_per_packet_ * column_bytes_ + (legacy_ ? 0 : kEudpFooterBytes);
  imu_measurements_ = static_cast<std::size_t>(metadata.imu_measurements_per_packet);
  imu_packet_bytes_ =
      imu_profile_ == OusterImuProfile::kAccel32Gyro32Nmea
          ? kEudpHeaderBytes + kNmeaBlockBytes + imu_measurements_ * kImuMeasurementBytes + kEudpFooterBytes
          : kLegacyImuBytes;
}

const OusterFieldLayout* OusterPacketFormat::Find(OusterField field) const {
  for (const OusterFieldLayout& f : *fields_)
    if (f.field == field) return &f;
  return nullptr;
}

void OusterPacketFormat::CheckLidarPacket(ByteSpan packet, const std::string& what) const {
  if (profile_ == OusterLidarProfile::kOff)
    throw InputError(fmt::format("{}: a lidar packet, but the metadata says udp_profile_lidar OFF", what));
  if (packet.size() != lidar_packet_bytes_) {
    throw InputError(fmt::format(
        "{}: lidar packet of {} bytes; profile {} with {} pixels x {} columns per packet has {} bytes", what,
        packet.size(), ToString(profile_), pixels_per_column_, columns_per_packet_, lidar_packet_bytes_));
  }
}

std::size_t OusterPacketFormat::ColumnOffset(std::size_t column) const {
  return packet_header_bytes_ + column * column_bytes_;
}

std::uint32_t OusterPacketFormat::FrameId(ByteSpan packet) const {
  if (legacy_) return Load<std::uint16_t>(packet, 10);  // column 0's frame id
  if (fusa_) return Load<std::uint32_t>(packet, 4);
  return Load<std::uint16_t>(packet, 2);
}

std::uint32_t OusterPacketFormat::InitId(ByteSpan packet) const {
  if (legacy_) return 0;
  return Load<std::uint32_t>(packet, fusa_ ? 1 : 4) & 0x00ffffffu;
}

OusterColumnHeader OusterPacketFormat::Column(ByteSpan packet, std::size_t column) const {
  const std::size_t at = ColumnOffset(column);
  OusterColumnHeader header;
  header.timestamp_ns = Load<std::uint64_t>(packet, at);
  header.measurement_id = Load<std::uint16_t>(packet, at + 8);
  if (legacy_) {
    header.frame_id = Load<std::uint16_t>(packet, at + 10);
    header.encoder_count = Load<std::uint32_t>(packet, at + 12);
    header.status = Load<std::uint32_t>(packet, at + column_bytes_ - 4);
    header.valid = header.status == kLegacyValidStatus;
  } else {
    header.status = Load<std::uint16_t>(packet, at + 10);
    header.valid = (header.status & 1u) != 0;
  }
  return header;
}

std::uint64_t OusterPacketFormat::Pixel(ByteSpan packet, std::size_t column, std::size_t row,
                                        const OusterFieldLayout& field) const {
  const std::size_t pixel = ColumnOffset(column) + column_header_bytes_ + row * pixel_bytes_;
  const std::size_t first_byte = static_cast<std::size_t>(field.start_bit) / 8;
  const int bit = field.start_bit % 8;
  const std::size_t bytes = static_cast<std::size_t>(bit + field.width + 7) / 8;  // <= 5: inside the pixel
  std::uint64_t raw = 0;
  std::memcpy(&raw, packet.data() + pixel + first_byte, bytes);
  const std::uint64_t mask = field.width >= 64 ? ~0ull : ((1ull << field.width) - 1);
  return ((raw >> bit) & mask) << field.shift_left;
}

std::vector<OusterImuMeasurement> OusterPacketFormat::ParseImu(ByteSpan packet,
                                                               const std::string& what) const {
  if (imu_profile_ == OusterImuProfile::kOff)
    throw InputError(fmt::format("{}: an IMU packet, but the metadata says udp_profile_imu OFF", what));
  if (packet.size() != imu_packet_bytes_) {
    throw InputError(fmt::format(
        "{}: IMU packet of {} bytes; the {} IMU profile has {} bytes", what, packet.size(),
        imu_profile_ == OusterImuProfile::kLegacy ? "LEGACY" : "ACCEL32_GYRO32_NMEA", imu_packet_bytes_));
  }
  std::vector<OusterImuMeasurement> out;
  const auto vec3 = [&](std::size_t at) {
    return Eigen::Vector3d(Load<float>(packet, at), Load<float>(packet, at + 4), Load<float>(packet, at + 8));
  };
  if (imu_profile_ == OusterImuProfile::kLegacy) {
    OusterImuMeasurement m;
    m.timestamp_ns = Load<std::uint64_t>(packet, 16);  // gyro read time, as ouster-ros stamps its Imu
    m.accel_mps2 = vec3(24) * kStandardGravityMps2;
    m.gyro_rad_s = vec3(36) * (M_PI / 180.0);
    out.push_back(m);
    return out;
  }
  for (std::size_t i = 0; i < imu_measurements_; ++i) {
    const std::size_t at = kEudpHeaderBytes + kNmeaBlockBytes + i * kImuMeasurementBytes;
    if ((Load<std::uint16_t>(packet, at + 10) & 1u) == 0) continue;  // status bit 0: measurement valid
    OusterImuMeasurement m;
    m.timestamp_ns = Load<std::uint64_t>(packet, at);
    m.accel_mps2 = vec3(at + 12);
    m.gyro_rad_s = vec3(at + 24);
    out.push_back(m);
  }
  return out;
}

}  // namespace pgff::loaders

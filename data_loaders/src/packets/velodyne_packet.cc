// Packet layouts and the sensor clock of velodyne_packet.h.
#include "packets/velodyne_packet.h"

#include <fmt/format.h>

#include <cmath>

#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

constexpr std::size_t kPositionSensorsOffset = 14;  // 14 unused bytes first
constexpr std::size_t kPositionTimestampOffset = 198;
constexpr double kGyroDegPerSecPerLsb = 0.09766;
constexpr double kAccelGPerLsb = 0.001221;
constexpr double kStandardGravityMps2 = 9.80665;
constexpr double kDegToRad = M_PI / 180.0;
constexpr std::int64_t kHourUs = 3'600'000'000LL;

int TwosComplement12(std::uint16_t raw) {
  const int value = raw & 0x0FFF;
  return (value & 0x0800) ? value - 0x1000 : value;
}

}  // namespace

VelodyneDataPacket ParseVelodyneDataPacket(ByteSpan payload, const std::string& what) {
  if (payload.size() != kVelodyneDataPacketBytes) {
    throw InputError(fmt::format("{}: expected a {}-byte Velodyne data packet, found {} bytes", what,
                                 kVelodyneDataPacketBytes, payload.size()));
  }
  ByteCursor cursor(payload, what);
  VelodyneDataPacket packet;
  for (int b = 0; b < kVelodyneBlocks; ++b) {
    VelodyneBlock& block = packet.blocks[b];
    block.flag = cursor.Read<std::uint16_t>("block flag");
    if (block.flag != kUpperBlockFlag && block.flag != kLowerBlockFlag) {
      throw InputError(fmt::format("{}: block {}: expected the flag bytes FF EE or FF DD, found {:02X} {:02X}",
                                   what, b, block.flag & 0xFF, block.flag >> 8));
    }
    block.azimuth = cursor.Read<std::uint16_t>("azimuth");
    if (block.azimuth > kAzimuthUnitsPerTurn) {  // 36000 itself occurs in real recordings (= 0)
      throw InputError(fmt::format("{}: block {}: expected an azimuth of at most 36000 (0.01 deg), found {}", what,
                                   b, block.azimuth));
    }
    for (int c = 0; c < kVelodyneChannelsPerBlock; ++c) {
      block.distance[c] = cursor.Read<std::uint16_t>("distance");
      block.reflectivity[c] = cursor.Read<std::uint8_t>("reflectivity");
    }
  }
  packet.toh_us = cursor.Read<std::uint32_t>("timestamp");
  packet.return_mode = cursor.Read<std::uint8_t>("return mode");
  packet.product_id = cursor.Read<std::uint8_t>("product id");
  return packet;
}

Hdl32PositionReading ParseVelodynePositionPacket(ByteSpan payload, const std::string& what) {
  if (payload.size() != kVelodynePositionPacketBytes) {
    throw InputError(fmt::format("{}: expected a {}-byte Velodyne position packet, found {} bytes", what,
                                 kVelodynePositionPacketBytes, payload.size()));
  }
  ByteCursor cursor(payload, what);
  cursor.Seek(kPositionSensorsOffset, "sensor readings");
  Hdl32PositionReading reading;
  for (int i = 0; i < 3; ++i) {
    const std::uint16_t raw[4] = {cursor.Read<std::uint16_t>("gyro"), cursor.Read<std::uint16_t>("temperature"),
                                  cursor.Read<std::uint16_t>("accel x"), cursor.Read<std::uint16_t>("accel y")};
    reading.gyro[i] = TwosComplement12(raw[0]);
    reading.temperature[i] = TwosComplement12(raw[1]);
    reading.accel_x[i] = TwosComplement12(raw[2]);
    reading.accel_y[i] = TwosComplement12(raw[3]);
    for (std::uint16_t r : raw) reading.all_zero = reading.all_zero && r == 0;
  }
  cursor.Seek(kPositionTimestampOffset, "timestamp");
  reading.toh_us = cursor.Read<std::uint32_t>("timestamp");
  return reading;
}

ImuSample ImuFromHdl32Position(const Hdl32PositionReading& r) {
  const double accel_scale = kAccelGPerLsb * kStandardGravityMps2;
  const double gyro_scale = kGyroDegPerSecPerLsb * kDegToRad;
  ImuSample sample;
  sample.accel_mps2 = accel_scale * Eigen::Vector3d(0.5 * (r.accel_y[0] + r.accel_x[2]),
                                                    -0.5 * (r.accel_y[1] + r.accel_y[2]),
                                                    0.5 * (r.accel_x[0] + r.accel_x[1]));
  sample.gyro_rad_s = gyro_scale * Eigen::Vector3d(r.gyro[1], -r.gyro[0], r.gyro[2]);
  return sample;
}

TimeNs VelodyneClock::ToHost(std::uint32_t toh_us, TimeNs host_stamp_ns) {
  if (anchored_) {
    const std::int64_t step_us = static_cast<std::int64_t>(toh_us) - last_toh_us_;
    if (step_us < -kHourUs / 2) ++hours_;
    if (step_us > kHourUs / 2) --hours_;
  }
  last_toh_us_ = toh_us;
  const TimeNs sensor_ns = (hours_ * kHourUs + toh_us) * 1000;
  if (!anchored_ || std::abs(sensor_ns + offset_ns_ - host_stamp_ns) > kReanchorNs) {
    reanchors_ += anchored_;
    anchored_ = true;
    offset_ns_ = host_stamp_ns - sensor_ns;
  }
  return sensor_ns + offset_ns_;
}

}  // namespace pgff::loaders

// The byte layouts of the Velodyne legacy packets (VLP-16 manual 63-9243 ch. 9, HDL-32E manual 63-9113
// appendices, HDL-64E S3 manual 63-HDL64ES3), and the sensor clock. All little-endian.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "bag/byte_span.h"
#include "pgff/common/imu.h"
#include "pgff/common/time.h"

namespace pgff::loaders {

inline constexpr std::size_t kVelodyneDataPacketBytes = 1206;     // 12 x 100 + 4 + 2
inline constexpr std::size_t kVelodynePositionPacketBytes = 512;  // HDL-32E and VLP position packet
inline constexpr int kVelodyneBlocks = 12;
inline constexpr int kVelodyneChannelsPerBlock = 32;
inline constexpr std::uint16_t kUpperBlockFlag = 0xEEFF;  // bytes FF EE: lasers 0-31
inline constexpr std::uint16_t kLowerBlockFlag = 0xDDFF;  // bytes FF DD: HDL-64E lasers 32-63
inline constexpr std::uint16_t kAzimuthUnitsPerTurn = 36000;  // azimuth in 0.01 degree

/// Factory byte 1 (offset 1204): the return mode.
enum class VelodyneReturnMode : std::uint8_t { kStrongest = 0x37, kLast = 0x38, kDual = 0x39 };
/// Factory byte 2 (offset 1205): the product id.
inline constexpr std::uint8_t kProductHdl32e = 0x21, kProductVlp16 = 0x22, kProductPuckLite = 0x23,
                              kProductPuckHiRes = 0x24, kProductVlp32c = 0x28;

struct VelodyneBlock {
  std::uint16_t flag = 0;
  std::uint16_t azimuth = 0;  ///< 0.01 degree, [0, 36000] (36000 seen in real data, = 0)
  std::array<std::uint16_t, kVelodyneChannelsPerBlock> distance{};  ///< raw units (calibration resolution)
  std::array<std::uint8_t, kVelodyneChannelsPerBlock> reflectivity{};
};

struct VelodyneDataPacket {
  std::array<VelodyneBlock, kVelodyneBlocks> blocks;
  std::uint32_t toh_us = 0;  ///< microseconds past the top of the hour, first firing (HDL-64E: last)
  std::uint8_t return_mode = 0;
  std::uint8_t product_id = 0;
};

/// Throws InputError naming `what` for a payload that is not 1206 bytes, a block flag other than FFEE /
/// FFDD, or an azimuth > 36000.
VelodyneDataPacket ParseVelodyneDataPacket(ByteSpan payload, const std::string& what);

/// The three ADIS16xxx readings of an HDL-32E position packet (HDL-32E manual, appendix "Position
/// packet"): at byte 14 + 8 i: gyro, temperature, accel x, accel y of sensor i, each a 12-bit two's
/// complement value in the low bits; the timestamp at byte 198.
struct Hdl32PositionReading {
  std::array<int, 3> gyro{}, temperature{}, accel_x{}, accel_y{};
  std::uint32_t toh_us = 0;
  bool all_zero = true;  ///< the sensor fields are all zero (a VLP position packet: no IMU)
};

Hdl32PositionReading ParseVelodynePositionPacket(ByteSpan payload, const std::string& what);

/// The IMU sample of one reading, in the LiDAR frame of the points (x right, y forward at azimuth 0,
/// z up): gyro 0.09766 deg/s per LSB, accel 0.001221 g per LSB (manual, and VeloView's position reader).
/// Axes, found on the static monterey recording: accel 1 x and accel 2 x both read +0.96 g (the vertical),
/// accel 1 y ~ accel 3 x and accel 2 y ~ accel 3 y pair up as the two horizontals, and each unit's gyro is
/// normal to its two accelerometer axes. So z = mean(accel 1 x, accel 2 x), x = mean(accel 1 y, accel 3 x),
/// y = -mean(accel 2 y, accel 3 y) (the sign from the ground plane of the same recording, tilted toward +y),
/// gyro x = gyro 2, y = -gyro 1, z = gyro 3. The sign of x and the gyro signs are not observable on a
/// static recording: unverified. stamp_ns is left 0.
ImuSample ImuFromHdl32Position(const Hdl32PositionReading& reading);

/// The sensor's top-of-hour microsecond counter put on the host clock: hour wraps are unwrapped (a jump
/// back by more than half an hour is the next hour), and the first packet (data or position) fixes the
/// offset host - sensor; afterwards stamps follow the sensor's clock, so LiDAR and IMU share one clock
/// with the sensor's microsecond spacing and sit within the first packet's transport latency of the host
/// clock. When the mapped stamp drifts more than `kReanchorNs` from the host (counter reset, GPS lock),
/// the offset is re-fixed and counted.
class VelodyneClock {
 public:
  static constexpr TimeNs kReanchorNs = 1'000'000'000;

  TimeNs ToHost(std::uint32_t toh_us, TimeNs host_stamp_ns);
  std::size_t Reanchors() const { return reanchors_; }

 private:
  bool anchored_ = false;
  std::uint32_t last_toh_us_ = 0;
  std::int64_t hours_ = 0;
  TimeNs offset_ns_ = 0;
  std::size_t reanchors_ = 0;
};

}  // namespace pgff::loaders

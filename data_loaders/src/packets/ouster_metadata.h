// Ouster sensor metadata (the JSON the sensor serves at /api/v1/sensor/metadata and the SDK writes beside a
// pcap, or a ROS driver publishes on /os_node/metadata), in its two layouts:
//   flat (fw 1.x - 2.x, SDK <= 0.3): beam_altitude_angles, beam_azimuth_angles,
//   lidar_origin_to_beam_origin_mm,
//     lidar_to_sensor_transform, imu_to_sensor_transform, prod_line, build_rev at the top level, the packet
//     layout under data_format (absent on fw 1.x: then lidar_mode and the beam count say it);
//   nested (fw 2.4+ / 3.x, SDK >= 0.5): sensor_info, lidar_data_format, beam_intrinsics, imu_intrinsics,
//     lidar_intrinsics, config_params (and imu_data_format on fw 3.1+).
// Transforms are 4x4 row-major with translations in millimetres, as the sensor gives them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pgff::loaders {

/// udp_profile_lidar (Ouster Sensor Docs, "Lidar Data Packet Format"; ouster-sdk parsing.cpp profile table).
enum class OusterLidarProfile {
  kLegacy,                     // LEGACY: 16-byte column header, 12-byte pixels, 4-byte column status
  kRng19Rfl8Sig16Nir16,        // single return, 12-byte pixels
  kRng19Rfl8Sig16Nir16Dual,    // two returns, 16-byte pixels
  kRng15Rfl8Nir8,              // low data rate, 4-byte pixels, range in 8 mm units
  kRng15Rfl8Nir8Dual,          // low data rate, two returns, 8-byte pixels
  kFusaRng15Rfl8Nir8Dual,      // as kRng15Rfl8Nir8Dual with the FuSa packet header
  kFiveWordPixel,              // two returns, 20-byte pixels
  kRng19Rfl8Sig16Nir16Zone16,  // single return + zone mask, 12-byte pixels
  kRng15Rfl8Nir8Zone16,        // low data rate + zone mask, 8-byte pixels
  kOff,                        // lidar packets disabled (an IMU-only recording)
};
enum class OusterImuProfile {
  kLegacy,             // 48 bytes: sys ts, accel ts, gyro ts, accel xyz (g), gyro xyz (deg/s)
  kAccel32Gyro32Nmea,  // eUDP header, 100-byte NMEA block, N x 36-byte measurements (m/s^2, rad/s), footer
  kOff,
};
/// Packet header layout of the non-LEGACY profiles (config_params.header_type).
enum class OusterHeaderType { kStandard, kFusa };

/// The name the sensor uses ("RNG19_RFL8_SIG16_NIR16"); nullopt for a name this reader does not know.
std::optional<OusterLidarProfile> ParseOusterLidarProfile(std::string_view name);
std::optional<OusterImuProfile> ParseOusterImuProfile(std::string_view name);
std::string ToString(OusterLidarProfile profile);

struct OusterMetadata {
  std::string source;  ///< file name or "metadata topic": named in every error
  bool nested_layout = false;

  std::string prod_line;  ///< "OS-1-64", "OS-0-128", ...
  std::string prod_sn;
  std::string firmware;    ///< build_rev ("v2.3.0"), image_rev when build_rev is absent
  std::string lidar_mode;  ///< "1024x10"
  std::optional<std::uint32_t> initialization_id;

  int columns_per_frame = 0;
  int pixels_per_column = 0;
  int columns_per_packet = 0;
  std::array<int, 2> column_window{0, 0};  ///< first and last measurement id the sensor sends
  std::vector<int> pixel_shift_by_row;
  std::string lidar_profile_name = "LEGACY", imu_profile_name = "LEGACY";
  OusterLidarProfile lidar_profile = OusterLidarProfile::kLegacy;
  OusterImuProfile imu_profile = OusterImuProfile::kLegacy;
  OusterHeaderType header_type = OusterHeaderType::kStandard;
  int imu_measurements_per_packet = 1;  ///< ACCEL32_GYRO32_NMEA only

  std::vector<double> beam_altitude_deg, beam_azimuth_deg;
  double lidar_origin_to_beam_origin_mm = 0.0;
  Eigen::Matrix4d T_lidar_beam_mm = Eigen::Matrix4d::Identity();    ///< beam_to_lidar_transform
  Eigen::Matrix4d T_sensor_lidar_mm = Eigen::Matrix4d::Identity();  ///< lidar_to_sensor_transform
  Eigen::Matrix4d T_sensor_imu_mm = Eigen::Matrix4d::Identity();    ///< imu_to_sensor_transform

  int udp_port_lidar = 7502, udp_port_imu = 7503;
  /// Keys that were absent and took the SDK's documented default (fw 1.x files): one line each.
  std::vector<std::string> defaults_used;
};

/// Parses metadata JSON text. `source` names it in errors ("os1.json", "metadata topic"). Throws InputError
/// naming the source and the key (dotted path, "lidar_data_format.pixels_per_column") for a missing or
/// wrong-typed key, an unknown profile name, or values that disagree (beam count != pixels_per_column).
OusterMetadata ParseOusterMetadata(std::string_view json_text, const std::string& source);
OusterMetadata ReadOusterMetadata(const std::filesystem::path& path);

}  // namespace pgff::loaders

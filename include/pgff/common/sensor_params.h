// The LiDAR and its mounting (the sensor presets in src/app/presets/ set these).
#pragma once

#include <Eigen/Core>
#include <span>

#include "pgff/common/params.h"

namespace pgff {

/// LiDAR models the sensor presets name.
enum class LidarKind { kHdl32, kHdl64, kVlp16, kOs1_64, kGeneric };
inline constexpr EnumSpelling<LidarKind> kLidarKindSpellings[] = {
    {LidarKind::kHdl32, "hdl32"},   {LidarKind::kHdl64, "hdl64"},     {LidarKind::kVlp16, "vlp16"},
    {LidarKind::kOs1_64, "os1-64"}, {LidarKind::kGeneric, "generic"},
};
constexpr auto Spellings(LidarKind) {
  return std::span(kLidarKindSpellings);
}

struct SensorParams {
  LidarKind lidar_model = LidarKind::kHdl32;  ///< hdl32 | hdl64 | vlp16 | os1-64 | generic
  int num_rings = 32;                     ///< beams
  double scan_rate_hz = 10.0;             ///< sweeps per second
  double blind_m = 1.0;                   ///< points closer than this are dropped (vehicle body)
  double max_range_m = 100.0;             ///< points farther than this are dropped
  double imu_rate_hz = 100.0;             ///< nominal IMU rate (checks and simulator)
  /// T_imu_lidar: maps LiDAR-frame points into the IMU (body) frame; translation in metres and
  /// rotation as roll, pitch, yaw in degrees (R = Rz(yaw) Ry(pitch) Rx(roll)).
  Eigen::Vector3d t_imu_lidar_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_imu_lidar_deg = Eigen::Vector3d::Zero();

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("lidar_model", lidar_model, "", "LiDAR model: hdl32|hdl64|vlp16|os1-64|generic");
    v("num_rings", num_rings, "beams", "number of laser rings");
    v("scan_rate_hz", scan_rate_hz, "Hz", "sweep rate");
    v("blind_m", blind_m, "m", "minimum range kept");
    v("max_range_m", max_range_m, "m", "maximum range kept");
    v("imu_rate_hz", imu_rate_hz, "Hz", "nominal IMU rate");
    v("t_imu_lidar_m", t_imu_lidar_m, "m", "translation of T_imu_lidar (LiDAR origin in the IMU frame)");
    v("rpy_imu_lidar_deg", rpy_imu_lidar_deg, "deg", "rotation of T_imu_lidar as roll, pitch, yaw (ZYX)");
  }
};

}  // namespace pgff

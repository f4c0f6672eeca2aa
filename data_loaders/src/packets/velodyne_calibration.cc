// Built-in tables and the model names of velodyne_calibration.h; the file parsers are in
// velodyne_calibration_io.cc.
#include "packets/velodyne_calibration.h"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// VLP-16 manual (63-9243 Rev E), table 9-1: elevation by laser id, degrees.
constexpr std::array<double, 16> kVlp16ElevationDeg = {-15, 1, -13, 3, -11, 5, -9, 7,
                                                       -7,  9, -5,  11, -3, 13, -1, 15};

// HDL-32E manual (63-9113 Rev J), appendix: elevation by laser id, degrees.
constexpr std::array<double, 32> kHdl32eElevationDeg = {
    -30.67, -9.33, -29.33, -8.00, -28.00, -6.67, -26.67, -5.33, -25.33, -4.00, -24.00,
    -2.67,  -22.67, -1.33, -21.33, 0.00,  -20.00, 1.33,  -18.67, 2.67,  -17.33, 4.00,
    -16.00, 5.33,  -14.67, 6.67,  -13.33, 8.00,  -12.00, 9.33,  -10.67, 10.67};

// VLP-32C manual (63-9325 Rev B), table 9-2: {elevation, rot_correction} by laser id, degrees; the
// rot_correction is minus the manual's azimuth offset (VeloView and ROS subtract it from the azimuth),
// as in the sensor's factory calibration (bags/ros2_velodyne/calibration/VLP32.yaml).
constexpr std::array<std::array<double, 2>, 32> kVlp32cTableDeg = {{
    {-25, -1.4},    {-1, 4.2},      {-1.667, -1.4}, {-15.639, 1.4}, {-11.31, -1.4}, {0, 1.4},
    {-0.667, -4.2}, {-8.843, 1.4},  {-7.254, -1.4}, {0.333, 4.2},   {-0.333, -1.4}, {-6.148, 1.4},
    {-5.333, -4.2}, {1.333, 1.4},   {0.667, -4.2},  {-4, 1.4},      {-4.667, -1.4}, {1.667, 4.2},
    {1, -1.4},      {-3.667, 4.2},  {-3.333, -4.2}, {3.333, 1.4},   {2.333, -1.4},  {-2.667, 1.4},
    {-3, -1.4},     {7, 1.4},       {4.667, -1.4},  {-2.333, 4.2},  {-2, -4.2},     {15, 1.4},
    {10.333, -1.4}, {-1.333, 1.4},
}};

template <std::size_t N>
std::vector<VelodyneLaserCalibration> FromElevations(const std::array<double, N>& elevation_deg) {
  std::vector<VelodyneLaserCalibration> lasers(N);
  for (std::size_t i = 0; i < N; ++i) lasers[i].vert_correction_rad = elevation_deg[i] * kDegToRad;
  return lasers;
}

}  // namespace

std::string ModelName(VelodyneModel model) {
  switch (model) {
    case VelodyneModel::kVlp16: return "VLP-16";
    case VelodyneModel::kVlp32c: return "VLP-32C";
    case VelodyneModel::kHdl32e: return "HDL-32E";
    case VelodyneModel::kHdl64e: return "HDL-64E";
    case VelodyneModel::kUnknown: break;
  }
  return "unknown";
}

VelodyneCalibration DefaultVelodyneCalibration(VelodyneModel model) {
  VelodyneCalibration calibration;
  calibration.model = model;
  calibration.source = fmt::format("built-in {} table", ModelName(model));
  switch (model) {
    case VelodyneModel::kVlp16: calibration.lasers = FromElevations(kVlp16ElevationDeg); break;
    case VelodyneModel::kHdl32e: calibration.lasers = FromElevations(kHdl32eElevationDeg); break;
    case VelodyneModel::kVlp32c:
      calibration.lasers.resize(kVlp32cTableDeg.size());
      for (std::size_t i = 0; i < kVlp32cTableDeg.size(); ++i) {
        calibration.lasers[i].vert_correction_rad = kVlp32cTableDeg[i][0] * kDegToRad;
        calibration.lasers[i].rot_correction_rad = kVlp32cTableDeg[i][1] * kDegToRad;
      }
      // VLP-32C manual: distances are reported in 4 mm units (the factory YAML's distance_resolution).
      calibration.distance_resolution_m = 0.004;
      break;
    case VelodyneModel::kHdl64e:
    case VelodyneModel::kUnknown:
      throw InputError(fmt::format(
          "no built-in Velodyne calibration for {}: each HDL-64E is calibrated at the factory; give its "
          "db.xml or YAML file",
          ModelName(model)));
  }
  return calibration;
}

}  // namespace pgff::loaders

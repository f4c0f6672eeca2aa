// Per-laser calibration of the Velodyne legacy sensors (VLP-16, VLP-32C, HDL-32E, HDL-64E): read from the
// VeloView/Velodyne XML (boost serialization "DB": angles in degrees, distances in cm) or from the ROS
// velodyne_pointcloud / nebula YAML (radians, metres), or the built-in tables of the manuals. Stored in
// radians and metres whatever the source.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pgff::loaders {

enum class VelodyneModel { kUnknown, kVlp16, kVlp32c, kHdl32e, kHdl64e };

/// "VLP-16", "VLP-32C", "HDL-32E", "HDL-64E", "unknown".
std::string ModelName(VelodyneModel model);

struct VelodyneLaserCalibration {
  double rot_correction_rad = 0.0;   ///< azimuth offset; the laser's azimuth is the block's minus this
  double vert_correction_rad = 0.0;  ///< elevation angle
  double dist_correction_m = 0.0;    ///< added to the measured distance
  double dist_correction_x_m = 0.0;  ///< HDL-64E two-point correction (read, not applied: VeloView does not)
  double dist_correction_y_m = 0.0;
  double vert_offset_correction_m = 0.0;   ///< height of the laser's origin above the sensor origin
  double horiz_offset_correction_m = 0.0;  ///< sideways offset of the laser's origin
  double focal_distance_m = 0.0;           ///< HDL-64E intensity correction (read, not applied)
  double focal_slope = 0.0;
  int min_intensity = 0, max_intensity = 255;
};

struct VelodyneCalibration {
  /// Indexed by laser id (0..N-1): for the VLP-16 the firing's channel (dsr mod 16), for the HDL-64E
  /// upper-block lasers 0..31 and lower-block lasers 32..63.
  std::vector<VelodyneLaserCalibration> lasers;
  double distance_resolution_m = 0.002;  ///< metres per raw distance unit (XML distLSB_ is in cm)
  VelodyneModel model = VelodyneModel::kUnknown;  ///< from the laser count (16, 32, 64); 32 stays ambiguous
  std::string source;                             ///< file path or "built-in VLP-16 table"

  std::size_t NumLasers() const { return lasers.size(); }
};

/// The built-in table of a model from its manual (elevation and, for the VLP-32C, azimuth offsets; no
/// distance corrections). The HDL-64E has none (each unit is calibrated): an InputError asking for the file.
VelodyneCalibration DefaultVelodyneCalibration(VelodyneModel model);

/// Reads a .xml (VeloView) or .yaml/.yml (ROS) calibration. Throws InputError naming the file and the
/// element that is missing or malformed.
VelodyneCalibration ReadVelodyneCalibration(const std::filesystem::path& path);
VelodyneCalibration ParseVelodyneXml(const std::string& text, const std::string& what);
VelodyneCalibration ParseVelodyneYaml(const std::string& text, const std::string& what);

}  // namespace pgff::loaders

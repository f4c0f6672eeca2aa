// SequenceSource over a Velodyne pcap (VeloView / tcpdump capture): data packets (UDP 2368) decoded into
// sweeps by VelodyneDecoder, HDL-32E position packets (UDP 8308) as the IMU stream.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>

#include "packets/velodyne_decoder.h"
#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

struct VelodynePcapOptions {
  /// VeloView .xml or ROS .yaml; empty: the model's built-in table (not available for the HDL-64E).
  std::filesystem::path calibration_path;
  VelodyneReturns returns = VelodyneReturns::kAll;
  /// Forces the model; needed without a calibration file for early VLP-16 firmware, which reports the
  /// HDL-32E product id 0x21 (as the VeloView VLP-16 test recording does).
  VelodyneModel model = VelodyneModel::kUnknown;
  double min_range_m = 0.0;
  double max_range_m = std::numeric_limits<double>::infinity();
  std::uint16_t data_port = 2368;      ///< Velodyne default
  std::uint16_t position_port = 8308;  ///< Velodyne default
};

/// Frames are the sweeps (split at the azimuth wrap, the first and last partial ones included, as
/// VeloView counts them) with the IMU samples stamped in (previous sweep end, sweep end]. Throws
/// InputError naming the file and the pcap packet index for a bad packet, or a bad calibration file.
std::unique_ptr<SequenceSource> OpenVelodynePcap(const std::filesystem::path& path,
                                                 const VelodynePcapOptions& options = {});

}  // namespace pgff::loaders

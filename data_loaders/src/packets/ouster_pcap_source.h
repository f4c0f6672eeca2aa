// An Ouster recording as a SequenceSource: a pcap of the sensor's UDP stream (lidar packets on
// udp_port_lidar, IMU packets on udp_port_imu of the metadata) and the sensor's metadata JSON.
// Frames are the decoder's sweeps (ouster_decoder.h: points in the LIDAR frame, per-point time, signal
// or reflectivity as intensity, ring = row); each frame carries the IMU samples with stamps in
// (previous sweep end, this sweep end]. T_imu_lidar comes from the metadata (extrinsic_known).
#pragma once

#include <filesystem>
#include <memory>

#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

struct OusterPcapOptions {
  /// The metadata JSON; empty = beside the pcap: <stem>.json, else the one .json whose stem is a prefix
  /// of the pcap's stem or has the pcap's stem as a prefix (the SDK's "<name>_<n>.json" / "<name>.json").
  std::filesystem::path metadata_path;
};

/// The metadata file OpenOusterPcap uses for `pcap` when no path is given. Throws InputError naming the
/// pcap and what was looked for when there is none or several.
std::filesystem::path DefaultOusterMetadataPath(const std::filesystem::path& pcap);

/// Opens the pcap and its metadata. Throws InputError for a file that is not a classic pcap, metadata
/// that is missing or bad; Next() throws InputError naming the pcap and packet index for a packet of the
/// wrong size for the metadata's profile.
std::unique_ptr<SequenceSource> OpenOusterPcap(const std::filesystem::path& pcap,
                                               const OusterPcapOptions& options = {});

}  // namespace pgff::loaders

// Which sensor a pcap holds, from its first UDP datagrams: Velodyne (1206-byte data packets, UDP 2368, and
// 512-byte position packets, 8308) or Ouster (lidar 7502 / IMU 7503 by default, or any port when the
// metadata JSON beside the pcap names it).
#pragma once

#include <filesystem>
#include <string>

namespace pgff::loaders {

/// True when the file starts with a pcap or pcapng magic number.
bool IsPcapFile(const std::filesystem::path& path);

/// "velodyne-pcap" or "ouster-pcap"; throws InputError naming the file and the ports and sizes seen when it
/// is neither.
std::string DetectPcapSensor(const std::filesystem::path& path);

}  // namespace pgff::loaders

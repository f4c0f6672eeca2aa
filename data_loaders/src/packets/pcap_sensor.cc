// Pcap sensor detection (pcap_sensor.h).
#include "packets/pcap_sensor.h"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>

#include "packets/ouster_pcap_source.h"
#include "packets/pcap_reader.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {
constexpr std::size_t kDatagramsLooked = 200;
constexpr std::size_t kVelodyneDataBytes = 1206, kVelodynePositionBytes = 512;
}  // namespace

bool IsPcapFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint32_t magic = 0;
  if (!in.read(reinterpret_cast<char*>(&magic), sizeof magic)) return false;
  for (std::uint32_t m : {0xa1b2c3d4u, 0xa1b23c4du, 0x0a0d0d0au}) {
    if (magic == m || magic == __builtin_bswap32(m)) return true;
  }
  return false;
}

std::string DetectPcapSensor(const std::filesystem::path& path) {
  PcapReader reader(path);
  std::map<std::pair<std::uint16_t, std::size_t>, std::size_t> seen;  // (port, size) -> count
  for (std::size_t n = 0; n < kDatagramsLooked; ++n) {
    const std::optional<UdpDatagram> datagram = reader.Next();
    if (!datagram) break;
    const std::size_t size = datagram->payload.size();
    if (size == kVelodyneDataBytes || (datagram->dst_port == 8308 && size == kVelodynePositionBytes)) {
      return "velodyne-pcap";
    }
    if (datagram->dst_port == 7502 || datagram->dst_port == 7503) return "ouster-pcap";
    ++seen[{datagram->dst_port, size}];
  }
  try {
    DefaultOusterMetadataPath(path);  // Ouster on non-default ports, its metadata beside the pcap
    return "ouster-pcap";
  } catch (const InputError&) {
  }
  std::string ports;
  for (const auto& [key, count] : seen)
    ports += fmt::format(" port {} x {} bytes: {};", key.first, key.second, count);
  throw InputError(
      fmt::format("{}: neither Velodyne (1206-byte packets) nor Ouster (ports 7502/7503, or a "
                  "metadata .json beside the pcap) packets in its first {} datagrams;{}",
                  path.string(), kDatagramsLooked, ports.empty() ? " no UDP datagrams" : ports));
}

}  // namespace pgff::loaders

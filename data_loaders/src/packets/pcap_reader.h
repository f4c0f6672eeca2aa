// Streaming reader of the UDP datagrams in a classic libpcap capture file (the format VeloView and the
// Ouster SDK record): microsecond or nanosecond stamps, either byte order; link layers Ethernet (with VLAN
// tags), Linux cooked (SLL) and raw IPv4; IPv4 fragments reassembled (an Ouster 128-beam lidar packet is
// larger than an Ethernet frame). One datagram in memory at a time (plus fragments in flight), never the
// whole file. pcapng is recognised and refused with a clear error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/time.h"

namespace pgff::loaders {

struct UdpDatagram {
  TimeNs stamp_ns = 0;  ///< capture time of the (last fragment's) packet
  std::uint16_t src_port = 0, dst_port = 0;
  std::vector<std::uint8_t> payload;
  std::size_t packet_index = 0;   ///< index of the (last) pcap packet record, 0-based
  std::uint64_t file_offset = 0;  ///< byte offset of that record
};

class PcapReader {
 public:
  /// Opens and checks the global header. Throws InputError naming the file for a file that is not a
  /// classic pcap (including pcapng) or has an unsupported link type.
  explicit PcapReader(const std::filesystem::path& path);

  const std::filesystem::path& Path() const { return path_; }
  /// The next UDP datagram (other packets are passed over and counted), or nullopt at the end. A record cut
  /// short at the end of the file ends the stream with a warning (captures stopped mid-write are common);
  /// a record header claiming more than the snap length is an InputError naming the packet and offset.
  std::optional<UdpDatagram> Next();

  std::size_t PacketsRead() const { return packets_read_; }
  std::size_t NonUdpPackets() const { return non_udp_; }
  /// A truncated last record, fragments never completed, ...
  std::vector<std::string> Warnings() const;

 private:
  struct FragmentKey {
    std::uint32_t src = 0, dst = 0;
    std::uint16_t id = 0;
    bool operator<(const FragmentKey& other) const;
  };
  struct Fragments {
    std::vector<std::uint8_t> bytes;   ///< the IP payload, fragments placed at their offsets
    std::size_t received = 0;          ///< bytes received
    std::optional<std::size_t> total;  ///< known once the last fragment (MF = 0) arrived
  };

  bool ReadRecord(std::vector<std::uint8_t>& frame, TimeNs& stamp_ns);
  std::optional<UdpDatagram> ParseFrame(const std::vector<std::uint8_t>& frame, TimeNs stamp_ns);
  std::optional<UdpDatagram> ParseIpv4(const std::uint8_t* ip, std::size_t size, TimeNs stamp_ns);
  std::optional<UdpDatagram> ParseUdp(const std::uint8_t* udp, std::size_t size, TimeNs stamp_ns);

  std::filesystem::path path_;
  std::ifstream in_;
  std::uint64_t file_size_ = 0;
  bool swapped_ = false;
  bool nanoseconds_ = false;
  std::uint32_t snap_length_ = 0;
  std::uint32_t link_type_ = 0;
  std::size_t packets_read_ = 0;
  std::size_t non_udp_ = 0;
  std::uint64_t record_offset_ = 0;
  bool truncated_end_ = false;
  std::map<FragmentKey, Fragments> fragments_;
  std::size_t dropped_fragment_sets_ = 0;
};

}  // namespace pgff::loaders

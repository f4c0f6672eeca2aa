// Classic pcap records -> link layer -> IPv4 (with fragment reassembly) -> UDP (pcap_reader.h).
// Format: https://www.tcpdump.org/manpages/pcap-savefile.5.html; link types:
// https://www.tcpdump.org/linktypes.html.
#include "packets/pcap_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <tuple>

#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

constexpr std::uint32_t kMagicMicro = 0xa1b2c3d4, kMagicNano = 0xa1b23c4d, kMagicPcapng = 0x0a0d0d0a;
constexpr std::uint32_t kLinkNull = 0, kLinkEthernet = 1, kLinkRaw = 101, kLinkSll = 113, kLinkIpv4 = 228;
constexpr std::size_t kGlobalHeaderBytes = 24, kRecordHeaderBytes = 16;
constexpr std::uint32_t kMaxRecordBytes = 262144;  // libpcap's MAXIMUM_SNAPLEN
constexpr std::size_t kMaxFragmentSets = 256;      // datagrams in reassembly at once

std::uint32_t Swap32(std::uint32_t v) {
  return __builtin_bswap32(v);
}
std::uint16_t Be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
std::uint32_t Be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

}  // namespace

bool PcapReader::FragmentKey::operator<(const FragmentKey& other) const {
  return std::tie(src, dst, id) < std::tie(other.src, other.dst, other.id);
}

PcapReader::PcapReader(const std::filesystem::path& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(fmt::format("{}: not a regular file (expected a pcap capture)", path.string()));
  }
  file_size_ = std::filesystem::file_size(path, ec);
  in_.open(path, std::ios::binary);
  std::uint8_t header[kGlobalHeaderBytes];
  if (!in_ || !in_.read(reinterpret_cast<char*>(header), sizeof header)) {
    throw InputError(fmt::format("{}: cannot read the 24-byte pcap file header", path.string()));
  }
  std::uint32_t magic, snap, link;
  std::memcpy(&magic, header, 4);
  std::memcpy(&snap, header + 16, 4);
  std::memcpy(&link, header + 20, 4);
  if (magic == kMagicPcapng) {
    throw InputError(
        fmt::format("{}: a pcapng capture; pgff reads classic pcap (convert with "
                    "`editcap -F pcap in.pcapng out.pcap`)",
                    path.string()));
  }
  swapped_ = magic == Swap32(kMagicMicro) || magic == Swap32(kMagicNano);
  if (swapped_) magic = Swap32(magic), snap = Swap32(snap), link = Swap32(link);
  if (magic != kMagicMicro && magic != kMagicNano) {
    throw InputError(fmt::format("{}: not a pcap capture (magic {:#010x}, expected {:#010x} or {:#010x})",
                                 path.string(), magic, kMagicMicro, kMagicNano));
  }
  nanoseconds_ = magic == kMagicNano;
  snap_length_ = std::min(snap == 0 ? kMaxRecordBytes : snap, kMaxRecordBytes);
  link_type_ = link & 0x0fffffff;  // the upper bits carry FCS information
  if (link_type_ != kLinkNull && link_type_ != kLinkEthernet && link_type_ != kLinkRaw &&
      link_type_ != kLinkSll && link_type_ != kLinkIpv4) {
    throw InputError(
        fmt::format("{}: link type {} is not supported (expected Ethernet 1, Linux SLL 113, raw IP "
                    "101/228 or BSD loopback 0)",
                    path.string(), link_type_));
  }
  record_offset_ = kGlobalHeaderBytes;
}

bool PcapReader::ReadRecord(std::vector<std::uint8_t>& frame, TimeNs& stamp_ns) {
  std::uint32_t header[4];
  in_.read(reinterpret_cast<char*>(header), kRecordHeaderBytes);
  if (in_.gcount() == 0) return false;
  if (in_.gcount() != static_cast<std::streamsize>(kRecordHeaderBytes)) {
    truncated_end_ = true;
    return false;
  }
  if (swapped_) std::transform(header, header + 4, header, Swap32);
  const std::uint32_t included = header[2];
  if (included > snap_length_ && included > kMaxRecordBytes) {
    throw InputError(
        fmt::format("{}: packet {} at byte {}: record claims {} bytes, more than the snap length {}",
                    path_.string(), packets_read_, record_offset_, included, snap_length_));
  }
  frame.resize(included);
  in_.read(reinterpret_cast<char*>(frame.data()), included);
  if (in_.gcount() != static_cast<std::streamsize>(included)) {
    truncated_end_ = true;
    return false;
  }
  stamp_ns = static_cast<TimeNs>(header[0]) * kNsPerSecond +
             static_cast<TimeNs>(header[1]) * (nanoseconds_ ? 1 : 1000);
  ++packets_read_;
  return true;
}

std::optional<UdpDatagram> PcapReader::Next() {
  std::vector<std::uint8_t> frame;
  TimeNs stamp_ns = 0;
  while (true) {
    const std::uint64_t offset = record_offset_;
    if (!ReadRecord(frame, stamp_ns)) return std::nullopt;
    record_offset_ += kRecordHeaderBytes + frame.size();
    if (std::optional<UdpDatagram> datagram = ParseFrame(frame, stamp_ns)) {
      datagram->packet_index = packets_read_ - 1;
      datagram->file_offset = offset;
      return datagram;
    }
  }
}

std::optional<UdpDatagram> PcapReader::ParseFrame(const std::vector<std::uint8_t>& frame, TimeNs stamp_ns) {
  const std::uint8_t* p = frame.data();
  std::size_t size = frame.size();
  std::size_t ip_at = 0;
  std::uint16_t ether_type = 0x0800;
  if (link_type_ == kLinkEthernet) {
    if (size < 14) return (++non_udp_, std::nullopt);
    ether_type = Be16(p + 12);
    ip_at = 14;
    while ((ether_type == 0x8100 || ether_type == 0x88a8) && size >= ip_at + 4) {  // VLAN tags
      ether_type = Be16(p + ip_at + 2);
      ip_at += 4;
    }
  } else if (link_type_ == kLinkSll) {
    if (size < 16) return (++non_udp_, std::nullopt);
    ether_type = Be16(p + 14);
    ip_at = 16;
  } else if (link_type_ == kLinkNull) {
    ip_at = 4;
  }
  if (ether_type != 0x0800 || size < ip_at + 20) return (++non_udp_, std::nullopt);
  return ParseIpv4(p + ip_at, size - ip_at, stamp_ns);
}

std::optional<UdpDatagram> PcapReader::ParseIpv4(const std::uint8_t* ip, std::size_t size, TimeNs stamp_ns) {
  const std::size_t header_bytes = (ip[0] & 0x0f) * 4u;
  if ((ip[0] >> 4) != 4 || header_bytes < 20 || header_bytes > size || ip[9] != 17) {
    return (++non_udp_, std::nullopt);
  }
  const std::size_t total = std::min<std::size_t>(Be16(ip + 2), size);  // Ethernet pads short frames
  if (total < header_bytes) return (++non_udp_, std::nullopt);
  const std::uint16_t flags_offset = Be16(ip + 6);
  const bool more_fragments = flags_offset & 0x2000;
  const std::size_t fragment_at = (flags_offset & 0x1fff) * 8u;
  const std::uint8_t* payload = ip + header_bytes;
  const std::size_t payload_bytes = total - header_bytes;
  if (!more_fragments && fragment_at == 0) return ParseUdp(payload, payload_bytes, stamp_ns);

  const FragmentKey key{Be32(ip + 12), Be32(ip + 16), Be16(ip + 4)};
  if (!fragments_.count(key) && fragments_.size() >= kMaxFragmentSets) {
    fragments_.erase(fragments_.begin());  // a datagram whose fragments never all came
    ++dropped_fragment_sets_;
  }
  Fragments& set = fragments_[key];
  if (set.bytes.size() < fragment_at + payload_bytes) set.bytes.resize(fragment_at + payload_bytes);
  std::memcpy(set.bytes.data() + fragment_at, payload, payload_bytes);
  set.received += payload_bytes;
  if (!more_fragments) set.total = fragment_at + payload_bytes;
  if (!set.total || set.received < *set.total) return std::nullopt;
  const std::vector<std::uint8_t> datagram = std::move(set.bytes);
  const std::size_t datagram_bytes = *set.total;
  fragments_.erase(key);
  return ParseUdp(datagram.data(), datagram_bytes, stamp_ns);
}

std::optional<UdpDatagram> PcapReader::ParseUdp(const std::uint8_t* udp, std::size_t size, TimeNs stamp_ns) {
  if (size < 8) return (++non_udp_, std::nullopt);
  const std::size_t length = Be16(udp + 4);
  if (length < 8 || length > size) return (++non_udp_, std::nullopt);  // cut by the snap length
  UdpDatagram datagram;
  datagram.stamp_ns = stamp_ns;
  datagram.src_port = Be16(udp);
  datagram.dst_port = Be16(udp + 2);
  datagram.payload.assign(udp + 8, udp + length);
  return datagram;
}

std::vector<std::string> PcapReader::Warnings() const {
  std::vector<std::string> warnings;
  if (truncated_end_) {
    warnings.push_back(
        fmt::format("{}: the last packet record (byte {}) is cut short: the capture ends mid-write",
                    path_.string(), record_offset_));
  }
  if (dropped_fragment_sets_ + fragments_.size() > 0) {
    warnings.push_back(fmt::format("{}: {} IP-fragmented datagrams never completed (fragments lost)",
                                   path_.string(), dropped_fragment_sets_ + fragments_.size()));
  }
  return warnings;
}

}  // namespace pgff::loaders

// PcapFrames (pcap_frames.h).
#include "packets/pcap_frames.h"

#include <fmt/format.h>

#include <utility>

namespace pgff::loaders {

PcapFrames::PcapFrames(const std::filesystem::path& pcap, SweepDecoder& decoder, int lidar_port, int imu_port)
    : path_(pcap.string()), reader_(pcap), decoder_(decoder), lidar_port_(lidar_port), imu_port_(imu_port) {}

bool PcapFrames::Pump() {
  if (ended_) return false;
  const std::optional<UdpDatagram> datagram = reader_.Next();
  if (!datagram) {
    if (std::optional<Scan> last = decoder_.Finish()) frames_.AddSweep(std::move(*last));
    frames_.Finish();
    ended_ = true;
    return false;
  }
  ++datagrams_;
  PacketKind kind;
  if (datagram->dst_port == lidar_port_) {
    kind = PacketKind::kLidar;
  } else if (datagram->dst_port == imu_port_) {
    kind = PacketKind::kImu;
    ++imu_datagrams_;
  } else {
    ++other_datagrams_;
    return true;
  }
  const std::string what = fmt::format("{}: packet {} (byte {}, UDP port {})", path_, datagram->packet_index,
                                       datagram->file_offset, datagram->dst_port);
  std::vector<Scan> sweeps;
  ImuSamples imu;
  decoder_.AddPacket(kind, datagram->payload, datagram->stamp_ns, what, sweeps, imu);
  for (Scan& sweep : sweeps) frames_.AddSweep(std::move(sweep));
  for (const ImuSample& sample : imu) frames_.AddImu(sample);
  return true;
}

std::optional<Frame> PcapFrames::Next() {
  std::optional<Frame> frame = frames_.Pop();
  while (!frame && Pump()) frame = frames_.Pop();
  if (!frame) frame = frames_.Pop();  // after the end every held sweep is complete
  return frame;
}

std::vector<std::string> PcapFrames::Warnings() const {
  std::vector<std::string> warnings = reader_.Warnings();
  for (std::string& warning : frames_.Warnings()) warnings.push_back(std::move(warning));
  if (other_datagrams_ > 0)
    warnings.push_back(fmt::format("{} UDP datagrams on other ports than lidar {} and IMU {} passed over",
                                   other_datagrams_, lidar_port_, imu_port_));
  return warnings;
}

}  // namespace pgff::loaders

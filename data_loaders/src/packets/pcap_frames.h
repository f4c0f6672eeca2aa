// The datagram pump both pcap sources share: UDP datagrams from a PcapReader are routed by destination
// port to a SweepDecoder (Velodyne or Ouster), and its sweeps and IMU samples are paired into Frames by
// the FrameAssembler that logs use too. Datagrams on other ports are passed over and counted.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "frames/frame_assembler.h"
#include "packets/pcap_reader.h"
#include "packets/sweep_decoder.h"

namespace pgff::loaders {

class PcapFrames {
 public:
  /// decoder must outlive this object. Frames do not wait for IMU samples until ExpectImu(true).
  PcapFrames(const std::filesystem::path& pcap, SweepDecoder& decoder, int lidar_port, int imu_port);

  /// Feeds one datagram to the decoder; false at the end of the pcap (the decoder's last sweep has then
  /// been handed to the assembler).
  bool Pump();
  /// Pumps until a frame is complete; nullopt at the end.
  std::optional<Frame> Next();
  /// Before the first Next: whether sweeps wait for the IMU samples up to their end.
  void ExpectImu(bool expect_imu) { frames_.ExpectImu(expect_imu); }

  std::size_t Datagrams() const { return datagrams_; }         ///< read so far, any port
  std::size_t ImuDatagrams() const { return imu_datagrams_; }  ///< read so far on the IMU port
  const std::string& Path() const { return path_; }
  /// The reader's, the assembler's and the passed-over ports' warnings (the decoder has its own).
  std::vector<std::string> Warnings() const;

 private:
  std::string path_;
  PcapReader reader_;
  SweepDecoder& decoder_;
  int lidar_port_;
  int imu_port_;
  FrameAssembler frames_{false};
  std::size_t datagrams_ = 0, imu_datagrams_ = 0, other_datagrams_ = 0;
  bool ended_ = false;
};

}  // namespace pgff::loaders

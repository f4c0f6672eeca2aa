// Packet topics of logs and the pcap sources, both on the packet decoders (lidar_packets.h, log_source.h).
#include "logs/lidar_packets.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "logs/log_source.h"
#include "msgs/decode.h"
#include "packets/ouster_decoder.h"
#include "packets/ouster_pcap_source.h"
#include "packets/pcap_reader.h"
#include "packets/velodyne_calibration.h"
#include "packets/velodyne_decoder.h"
#include "packets/velodyne_pcap_source.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

VelodyneReturns ParseReturns(const std::string& mode) {
  if (mode == "both" || mode.empty()) return VelodyneReturns::kAll;
  if (mode == "strongest") return VelodyneReturns::kStrongest;
  if (mode == "last") return VelodyneReturns::kLast;
  throw InputError(fmt::format("--return-mode '{}': expected both, strongest or last", mode));
}

// A SweepDecoder behind the LidarMessages interface; the message -> payload step differs per topic type.
class PacketMessages : public LidarMessages {
 public:
  explicit PacketMessages(std::unique_ptr<SweepDecoder> decoder) : decoder_(std::move(decoder)) {}

  void Finish(std::vector<Scan>& sweeps) override {
    if (std::optional<Scan> last = decoder_->Finish()) sweeps.push_back(std::move(*last));
  }
  std::string Model() const override { return decoder_->Model(); }
  std::optional<Eigen::Isometry3d> ExtrinsicImuLidar() const override {
    return decoder_->ExtrinsicImuLidar();
  }
  std::string PointTimeNote() const override { return decoder_->PointTimeNote(); }
  std::vector<std::string> Warnings() const override { return decoder_->Warnings(); }

 protected:
  std::unique_ptr<SweepDecoder> decoder_;
};

// VeloView's frame (x right, y forward) is not the one ROS drivers publish (velodyne_pointcloud and nebula:
// x forward, y left, REP 103), and a bag's transforms refer to the ROS one: points from VelodyneScan topics
// are turned into it, p_ros = (y, -x, z). Pcaps stay in VeloView's frame, which its golden values use.
void ToRosFrame(Scan& sweep) {
  for (Eigen::Vector3f& p : sweep.points_lidar) p = Eigen::Vector3f(p.y(), -p.x(), p.z());
}

class VelodyneScanMessages : public PacketMessages {
 public:
  using PacketMessages::PacketMessages;
  void AddLidar(const LogTopic& topic, const LogMessage& message, const std::string& what,
                std::vector<Scan>& sweeps, ImuSamples& imu) override {
    const std::size_t before = sweeps.size();
    const msgs::VelodyneScan scan = msgs::DecodeVelodyneScan(topic, message.data, what);
    if (frame_id_.empty()) frame_id_ = scan.header.frame_id;
    DecodeVelodyneScan(scan, *decoder_, what, sweeps, imu);
    for (std::size_t i = before; i < sweeps.size(); ++i) ToRosFrame(sweeps[i]);
  }
  void Finish(std::vector<Scan>& sweeps) override {
    const std::size_t before = sweeps.size();
    PacketMessages::Finish(sweeps);
    for (std::size_t i = before; i < sweeps.size(); ++i) ToRosFrame(sweeps[i]);
  }
  std::string FrameId() const override { return frame_id_; }
  std::string PointTimeNote() const override {
    return decoder_->PointTimeNote() + "; points in the ROS driver frame (x forward, y left)";
  }

 private:
  std::string frame_id_;
};

// ouster_ros/PacketMsg carries one UDP payload; the host stamp is the time the log recorded it.
class OusterPacketMessages : public PacketMessages {
 public:
  using PacketMessages::PacketMessages;
  void AddLidar(const LogTopic& topic, const LogMessage& message, const std::string& what,
                std::vector<Scan>& sweeps, ImuSamples& imu) override {
    const msgs::Packet packet = msgs::DecodePacket(topic, message.data, what);
    decoder_->AddPacket(PacketKind::kLidar, packet.buf, message.log_stamp_ns, what, sweeps, imu);
  }
  void AddImuPacket(const LogTopic& topic, const LogMessage& message, const std::string& what,
                    ImuSamples& imu) override {
    const msgs::Packet packet = msgs::DecodePacket(topic, message.data, what);
    std::vector<Scan> none;
    decoder_->AddPacket(PacketKind::kImu, packet.buf, message.log_stamp_ns, what, none, imu);
  }
};

// The product id byte cannot be trusted alone: VeloView's VLP-16 test recording says HDL-32E (0x21), and
// decoded as an HDL-32E its points and "IMU" are wrong. The packet period can: a packet holds 12 blocks
// (6 firings in dual-return mode) of 110.592 us on a VLP-16 / Puck and of 46.08 us on an HDL-32E, whatever
// the spin rate. Without a calibration file, the period decides between the two.
VelodyneModel ModelFromPacketPeriod(const std::filesystem::path& pcap) {
  constexpr std::size_t kDataBytes = 1206, kPackets = 64;
  constexpr double kVlp16BlockUs = 110.592, kHdl32BlockUs = 46.08;
  PcapReader reader(pcap);
  std::vector<double> deltas_us;
  std::optional<std::uint32_t> previous_us;
  std::uint8_t product = 0, mode = 0;
  for (std::size_t n = 0; n < 4 * kPackets && deltas_us.size() < kPackets; ++n) {
    const std::optional<UdpDatagram> d = reader.Next();
    if (!d) break;
    if (d->payload.size() != kDataBytes) continue;
    std::uint32_t stamp_us = 0;
    std::memcpy(&stamp_us, d->payload.data() + 1200, sizeof stamp_us);
    mode = d->payload[1204];
    product = d->payload[1205];
    if (previous_us && stamp_us > *previous_us) deltas_us.push_back(stamp_us - *previous_us);
    previous_us = stamp_us;
  }
  if (deltas_us.size() < 8 || (product != kProductHdl32e && product != kProductVlp16))
    return VelodyneModel::kUnknown;
  std::nth_element(deltas_us.begin(), deltas_us.begin() + deltas_us.size() / 2, deltas_us.end());
  const double block_us = deltas_us[deltas_us.size() / 2] / (mode == 0x39 ? 6.0 : 12.0);  // 0x39: dual return
  if (std::abs(block_us - kVlp16BlockUs) < 0.05 * kVlp16BlockUs) return VelodyneModel::kVlp16;
  if (std::abs(block_us - kHdl32BlockUs) < 0.05 * kHdl32BlockUs) return VelodyneModel::kHdl32e;
  return VelodyneModel::kUnknown;
}

std::optional<VelodyneCalibration> Calibration(const LoaderOptions& options) {
  if (options.calibration_file.empty()) return std::nullopt;
  return ReadVelodyneCalibration(options.calibration_file);
}

}  // namespace

std::unique_ptr<LidarMessages> MakeVelodyneScanMessages(const LoaderOptions& options, const std::string&) {
  VelodyneDecoderOptions decoder_options;
  decoder_options.returns = ParseReturns(options.return_mode);
  return std::make_unique<VelodyneScanMessages>(
      std::make_unique<VelodyneDecoder>(Calibration(options), decoder_options));
}

std::unique_ptr<LidarMessages> MakeOusterPacketMessages(const std::string& metadata_json,
                                                        const LoaderOptions& options,
                                                        const std::string& log_name) {
  const std::string source =
      options.metadata_file.empty() ? fmt::format("{}: metadata topic", log_name) : options.metadata_file;
  return std::make_unique<OusterPacketMessages>(std::make_unique<OusterDecoder>(metadata_json, source));
}

std::unique_ptr<SequenceSource> OpenVelodynePcapSequence(const std::filesystem::path& path,
                                                         const LoaderOptions& options) {
  VelodynePcapOptions pcap_options;
  pcap_options.calibration_path = options.calibration_file;
  pcap_options.returns = ParseReturns(options.return_mode);
  if (options.calibration_file.empty()) pcap_options.model = ModelFromPacketPeriod(path);
  return OpenVelodynePcap(path, pcap_options);
}

std::unique_ptr<SequenceSource> OpenOusterPcapSequence(const std::filesystem::path& path,
                                                       const LoaderOptions& options) {
  OusterPcapOptions pcap_options;
  pcap_options.metadata_path = options.metadata_file;
  return OpenOusterPcap(path, pcap_options);
}

}  // namespace pgff::loaders

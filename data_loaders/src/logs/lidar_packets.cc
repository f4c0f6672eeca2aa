// Packet topics of logs and the pcap sources, both on the packet decoders (lidar_packets.h, log_source.h).
#include "logs/lidar_packets.h"

#include <fmt/format.h>

#include "logs/log_source.h"
#include "msgs/decode.h"
#include "packets/ouster_decoder.h"
#include "packets/ouster_pcap_source.h"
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
  std::optional<Eigen::Isometry3d> ExtrinsicImuLidar() const override { return decoder_->ExtrinsicImuLidar(); }
  std::string PointTimeNote() const override { return decoder_->PointTimeNote(); }
  std::vector<std::string> Warnings() const override { return decoder_->Warnings(); }

 protected:
  std::unique_ptr<SweepDecoder> decoder_;
};

class VelodyneScanMessages : public PacketMessages {
 public:
  using PacketMessages::PacketMessages;
  void AddLidar(const LogTopic& topic, const LogMessage& message, const std::string& what, std::vector<Scan>& sweeps,
                ImuSamples& imu) override {
    DecodeVelodyneScan(msgs::DecodeVelodyneScan(topic, message.data, what), *decoder_, what, sweeps, imu);
  }
};

// ouster_ros/PacketMsg carries one UDP payload; the host stamp is the time the log recorded it.
class OusterPacketMessages : public PacketMessages {
 public:
  using PacketMessages::PacketMessages;
  void AddLidar(const LogTopic& topic, const LogMessage& message, const std::string& what, std::vector<Scan>& sweeps,
                ImuSamples& imu) override {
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

std::unique_ptr<LidarMessages> MakeOusterPacketMessages(const std::string& metadata_json, const LoaderOptions& options,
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
  return OpenVelodynePcap(path, pcap_options);
}

std::unique_ptr<SequenceSource> OpenOusterPcapSequence(const std::filesystem::path& path,
                                                       const LoaderOptions& options) {
  OusterPcapOptions pcap_options;
  pcap_options.metadata_path = options.metadata_file;
  return OpenOusterPcap(path, pcap_options);
}

}  // namespace pgff::loaders

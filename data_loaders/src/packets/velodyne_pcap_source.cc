// OpenVelodynePcap (velodyne_pcap_source.h).
#include "packets/velodyne_pcap_source.h"

#include <fmt/format.h>

#include <deque>

#include "packets/pcap_reader.h"

namespace pgff::loaders {

namespace {

class VelodynePcapSource : public SequenceSource {
 public:
  VelodynePcapSource(const std::filesystem::path& path, const VelodynePcapOptions& options)
      : reader_(path), options_(options), decoder_(Calibration(options), DecoderOptions(options)) {
    info_.format = "velodyne-pcap";
    info_.path = path.string();
    info_.has_point_time = true;
    // The model is known at the first data packet: read up to it so Info() is complete.
    while (decoder_.ModelId() == VelodyneModel::kUnknown && ReadDatagram()) {
    }
    info_.lidar_model = decoder_.Model();
    info_.has_imu = decoder_.HasImu();
    info_.point_time_note = decoder_.PointTimeNote();
    RefreshWarnings();
  }

  const SequenceInfo& Info() const override { return info_; }

  std::optional<Frame> Next() override {
    while (!FrontReady() && ReadDatagram()) {
    }
    if (sweeps_.empty() && !finished_) {
      finished_ = true;
      if (std::optional<Scan> last = decoder_.Finish()) sweeps_.push_back(std::move(*last));
    }
    RefreshWarnings();
    if (sweeps_.empty()) return std::nullopt;
    Frame frame;
    frame.index = frames_++;
    frame.scan = std::move(sweeps_.front());
    sweeps_.pop_front();
    const TimeNs end_ns = frame.scan.EndStampNs();
    while (!imu_.empty() && imu_.front().stamp_ns <= end_ns) {
      frame.imu.push_back(imu_.front());
      imu_.pop_front();
    }
    return frame;
  }

 private:
  static std::optional<VelodyneCalibration> Calibration(const VelodynePcapOptions& options) {
    if (options.calibration_path.empty()) return std::nullopt;
    return ReadVelodyneCalibration(options.calibration_path);
  }
  static VelodyneDecoderOptions DecoderOptions(const VelodynePcapOptions& options) {
    VelodyneDecoderOptions decoder;
    decoder.returns = options.returns;
    decoder.model = options.model;
    decoder.min_range_m = options.min_range_m;
    decoder.max_range_m = options.max_range_m;
    return decoder;
  }

  // A completed sweep is handed out once an IMU sample past its end was seen (samples are stamped by
  // the sensor, in order), so its IMU interval is complete; without an IMU at once.
  bool FrontReady() const {
    if (sweeps_.empty()) return false;
    if (!decoder_.HasImu()) return true;
    return last_imu_ns_ && *last_imu_ns_ > sweeps_.front().EndStampNs();
  }

  bool ReadDatagram() {
    std::optional<UdpDatagram> datagram = reader_.Next();
    if (!datagram) return false;
    const bool lidar = datagram->dst_port == options_.data_port;
    if (!lidar && datagram->dst_port != options_.position_port) {
      ++other_datagrams_;
      return true;
    }
    const std::string what = fmt::format("{}: packet {} (byte {})", info_.path, datagram->packet_index,
                                         datagram->file_offset);
    std::vector<Scan> sweeps;
    ImuSamples imu;
    decoder_.AddPacket(lidar ? PacketKind::kLidar : PacketKind::kImu, datagram->payload, datagram->stamp_ns, what,
                       sweeps, imu);
    for (Scan& sweep : sweeps) sweeps_.push_back(std::move(sweep));
    for (const ImuSample& sample : imu) {
      imu_.push_back(sample);
      last_imu_ns_ = sample.stamp_ns;
    }
    return true;
  }

  void RefreshWarnings() {
    info_.warnings = decoder_.Warnings();
    for (const std::string& warning : reader_.Warnings()) info_.warnings.push_back(warning);
    if (other_datagrams_ > 0)
      info_.warnings.push_back(fmt::format("{} UDP datagrams on other ports than {} and {} passed over",
                                           other_datagrams_, options_.data_port, options_.position_port));
  }

  PcapReader reader_;
  VelodynePcapOptions options_;
  VelodyneDecoder decoder_;
  SequenceInfo info_;
  std::deque<Scan> sweeps_;
  std::deque<ImuSample> imu_;
  std::optional<TimeNs> last_imu_ns_;
  std::size_t frames_ = 0, other_datagrams_ = 0;
  bool finished_ = false;
};

}  // namespace

std::unique_ptr<SequenceSource> OpenVelodynePcap(const std::filesystem::path& path,
                                                 const VelodynePcapOptions& options) {
  return std::make_unique<VelodynePcapSource>(path, options);
}

}  // namespace pgff::loaders

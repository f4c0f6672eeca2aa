// OpenVelodynePcap (velodyne_pcap_source.h).
#include "packets/velodyne_pcap_source.h"

#include <fmt/format.h>

#include "packets/pcap_frames.h"

namespace pgff::loaders {

namespace {

class VelodynePcapSource : public SequenceSource {
 public:
  VelodynePcapSource(const std::filesystem::path& path, const VelodynePcapOptions& options)
      : decoder_(Calibration(options), DecoderOptions(options)),
        frames_(path, decoder_, options.data_port, options.position_port) {
    info_.format = "velodyne-pcap";
    info_.path = path.string();
    info_.has_point_time = true;
    // The model is known at the first data packet: read up to it so Info() is complete.
    while (decoder_.ModelId() == VelodyneModel::kUnknown && frames_.Pump()) {
    }
    info_.lidar_model = decoder_.Model();
    info_.has_imu = decoder_.HasImu();
    frames_.ExpectImu(info_.has_imu);
    info_.point_time_note = decoder_.PointTimeNote();
    RefreshWarnings();
  }

  const SequenceInfo& Info() const override { return info_; }

  std::optional<Frame> Next() override {
    std::optional<Frame> frame = frames_.Next();
    RefreshWarnings();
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

  void RefreshWarnings() {
    info_.warnings = decoder_.Warnings();
    for (std::string& warning : frames_.Warnings()) info_.warnings.push_back(std::move(warning));
  }

  VelodyneDecoder decoder_;
  PcapFrames frames_;  // after decoder_, which it feeds
  SequenceInfo info_;
};

}  // namespace

std::unique_ptr<SequenceSource> OpenVelodynePcap(const std::filesystem::path& path,
                                                 const VelodynePcapOptions& options) {
  return std::make_unique<VelodynePcapSource>(path, options);
}

}  // namespace pgff::loaders

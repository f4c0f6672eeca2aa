// Ouster pcap + metadata JSON as a SequenceSource (ouster_pcap_source.h).
#include "packets/ouster_pcap_source.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <string>
#include <vector>

#include "packets/ouster_decoder.h"
#include "packets/pcap_frames.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

// How far Open reads for an IMU packet to set has_imu: at 100 Hz IMU vs ~1280 lidar packets/s an IMU
// packet comes within the first few dozen datagrams of any recording that has them. What it reads is
// kept (a few sweeps, within the assembler's bound), not read twice.
constexpr std::size_t kImuProbeDatagrams = 2000;

bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.size() >= prefix.size() && text.compare(0, prefix.size(), prefix) == 0;
}

class OusterPcapSource : public SequenceSource {
 public:
  OusterPcapSource(const fs::path& pcap, const fs::path& metadata_path)
      : decoder_(ReadOusterMetadata(metadata_path)),
        frames_(pcap, decoder_, decoder_.Metadata().udp_port_lidar, decoder_.Metadata().udp_port_imu) {
    const OusterMetadata& m = decoder_.Metadata();
    info_.format = "ouster-pcap";
    info_.path = pcap.string();
    info_.lidar_model = decoder_.Model();
    info_.has_point_time = true;
    info_.point_time_note = decoder_.PointTimeNote();
    info_.T_imu_lidar = *decoder_.ExtrinsicImuLidar();
    info_.extrinsic_known = true;
    if (m.imu_profile != OusterImuProfile::kOff) {
      while (frames_.ImuDatagrams() == 0 && frames_.Datagrams() < kImuProbeDatagrams && frames_.Pump()) {
      }
    }
    info_.has_imu = m.imu_profile != OusterImuProfile::kOff && frames_.ImuDatagrams() > 0;
    frames_.ExpectImu(info_.has_imu);
    info_.streams.push_back(fmt::format("metadata: {} ({} {}, {}, {}x{} px)", metadata_path.string(),
                                        m.prod_line, m.firmware, m.lidar_profile_name, m.pixels_per_column,
                                        m.columns_per_frame));
    RefreshWarnings();
  }

  const SequenceInfo& Info() const override { return info_; }

  std::optional<Frame> Next() override {
    std::optional<Frame> frame = frames_.Next();
    RefreshWarnings();
    return frame;
  }

 private:
  void RefreshWarnings() {
    info_.warnings = decoder_.Warnings();
    for (std::string& w : frames_.Warnings()) info_.warnings.push_back(std::move(w));
  }

  OusterDecoder decoder_;
  PcapFrames frames_;  // after decoder_, which it feeds
  SequenceInfo info_;
};

}  // namespace

fs::path DefaultOusterMetadataPath(const fs::path& pcap) {
  const fs::path same_stem = fs::path(pcap).replace_extension(".json");
  if (fs::exists(same_stem)) return same_stem;
  const std::string stem = pcap.stem().string();
  const fs::path dir = pcap.has_parent_path() ? pcap.parent_path() : fs::path(".");
  std::vector<fs::path> candidates;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const fs::path& p = entry.path();
    const std::string json_stem = p.stem().string();
    if (p.extension() != ".json" || json_stem.ends_with("_digest")) continue;
    if (StartsWith(stem, json_stem) || StartsWith(json_stem, stem + "_")) candidates.push_back(p);
  }
  if (candidates.size() == 1) return candidates.front();
  if (candidates.empty())
    throw InputError(
        fmt::format("{}: no Ouster metadata JSON found ({} or a .json named like the pcap); "
                    "give its path",
                    pcap.string(), same_stem.string()));
  std::vector<std::string> names;
  for (const fs::path& c : candidates) names.push_back(c.filename().string());
  throw InputError(fmt::format("{}: several metadata JSON files match ({}); give the one to use",
                               pcap.string(), fmt::join(names, ", ")));
}

std::unique_ptr<SequenceSource> OpenOusterPcap(const fs::path& pcap, const OusterPcapOptions& options) {
  const fs::path metadata =
      options.metadata_path.empty() ? DefaultOusterMetadataPath(pcap) : options.metadata_path;
  return std::make_unique<OusterPcapSource>(pcap, metadata);
}

}  // namespace pgff::loaders

// The LiDAR stream decoders of a log (lidar_messages.h): PointCloud2 through the sweep assembler; packets
// through the pcap decoders (lidar_packets.cc).
#include "logs/lidar_messages.h"

#include <fmt/format.h>

#include "logs/lidar_packets.h"
#include "logs/pointcloud2_scan.h"
#include "logs/sweep_assembler.h"
#include "msgs/decode.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

class PointCloud2Messages : public LidarMessages {
 public:
  explicit PointCloud2Messages(const LoaderOptions& options) {
    cloud_options_.time_field = options.point_time_field;
    if (options.point_time_unit != "auto") cloud_options_.time_unit = ParseTimeUnit(options.point_time_unit);
  }

  void AddLidar(const LogTopic& topic, const LogMessage& message, const std::string& what,
                std::vector<Scan>& sweeps, ImuSamples&) override {
    const msgs::PointCloud2 cloud = msgs::DecodePointCloud2(topic, message.data, what);
    if (frame_id_.empty()) frame_id_ = cloud.header.frame_id;
    ScanConversion conversion = ToScan(cloud, cloud_options_, what);
    if (time_note_.empty()) time_note_ = conversion.time_note;
    dropped_non_finite_ += conversion.dropped_non_finite;
    dropped_origin_ += conversion.dropped_origin;
    for (ScanConversion& sweep : assembler_.Add(std::move(conversion)))
      sweeps.push_back(std::move(sweep.scan));
  }

  void Finish(std::vector<Scan>& sweeps) override {
    if (std::optional<ScanConversion> last = assembler_.Flush()) sweeps.push_back(std::move(last->scan));
  }

  std::string FrameId() const override { return frame_id_; }
  std::string PointTimeNote() const override {
    const std::string& assembly = assembler_.Report().note;
    return assembly.empty() ? time_note_ : fmt::format("{}; {}", time_note_, assembly);
  }
  std::vector<std::string> Warnings() const override {
    std::vector<std::string> warnings;
    if (dropped_non_finite_ > 0) {
      warnings.push_back(
          fmt::format("{} points with NaN / inf coordinates or time dropped (organised clouds' "
                      "holes)",
                      dropped_non_finite_));
    }
    if (dropped_origin_ > 0)
      warnings.push_back(fmt::format("{} points at (0, 0, 0) dropped (no return)", dropped_origin_));
    return warnings;
  }

 private:
  PointCloud2Options cloud_options_;
  SweepAssembler assembler_;
  std::string frame_id_, time_note_;
  std::size_t dropped_non_finite_ = 0, dropped_origin_ = 0;
};

}  // namespace

void LidarMessages::AddImuPacket(const LogTopic& topic, const LogMessage&, const std::string& what,
                                 ImuSamples&) {
  throw InputError(
      fmt::format("{}: IMU packets on {} need the Ouster LiDAR packets of the same sensor as the "
                  "LiDAR topic; choose a sensor_msgs/Imu topic or --imu-topic none",
                  what, topic.name));
}

std::unique_ptr<LidarMessages> MakeLidarMessages(const LogStreams& streams, const LoaderOptions& options,
                                                 const std::string& metadata_json,
                                                 const std::string& log_name) {
  switch (streams.lidar) {
    case LidarStreamKind::kPointCloud2:
      return std::make_unique<PointCloud2Messages>(options);
    case LidarStreamKind::kVelodyneScan:
      return MakeVelodyneScanMessages(options, log_name);
    case LidarStreamKind::kOusterPackets:
      if (metadata_json.empty()) {
        throw InputError(
            fmt::format("{}: Ouster packets need the sensor metadata: the log has no metadata topic; "
                        "give the JSON with --metadata",
                        log_name));
      }
      return MakeOusterPacketMessages(metadata_json, options, log_name);
  }
  throw InputError(fmt::format("{}: unknown LiDAR stream", log_name));
}

}  // namespace pgff::loaders

// The log export (log_export.h) on the MCAP and ROS 1 bag writers.
#include "pgff/loaders/log_export.h"

#include <fmt/format.h>

#include <deque>
#include <optional>

#include "bag/mcap_writer.h"
#include "bag/rosbag1_writer.h"
#include "logs/pointcloud2_scan.h"
#include "msgs/cdr.h"
#include "msgs/ros1_serialization.h"
#include "msgs/tf_encode.h"

namespace pgff::loaders {

namespace {
constexpr const char* kPointsTopic = "/points";
constexpr const char* kImuTopic = "/imu";
constexpr const char* kTfStaticTopic = "/tf_static";
constexpr const char* kGroundTruthTopic = "/ground_truth";
}  // namespace

class LogExportWriter::Impl {
 public:
  Impl(const std::filesystem::path& path, LogExportFormat format, const Eigen::Isometry3d& T_imu_lidar)
      : ros1_(format == LogExportFormat::kRosbag1) {
    if (ros1_) {
      bag_.emplace(path, Compression::kLz4);
      points_ = bag_->AddTopic(kPointsTopic, "sensor_msgs/PointCloud2",
                               msgs::ros1::KnownMd5("sensor_msgs/PointCloud2"),
                               msgs::ros1::Definition("sensor_msgs/PointCloud2"));
      imu_ = bag_->AddTopic(kImuTopic, "sensor_msgs/Imu", msgs::ros1::KnownMd5("sensor_msgs/Imu"),
                            msgs::ros1::Definition("sensor_msgs/Imu"));
      tf_ = bag_->AddTopic(kTfStaticTopic, "tf2_msgs/TFMessage", msgs::kTfMessageMd5,
                           msgs::TfMessageDefinitionRos1());
      gt_ = bag_->AddTopic(kGroundTruthTopic, "geometry_msgs/PoseStamped",
                           msgs::ros1::KnownMd5("geometry_msgs/PoseStamped"),
                           msgs::ros1::Definition("geometry_msgs/PoseStamped"));
    } else {
      mcap_.emplace(path);
      points_ = mcap_->AddRos2Topic(kPointsTopic, "sensor_msgs/msg/PointCloud2");
      imu_ = mcap_->AddRos2Topic(kImuTopic, "sensor_msgs/msg/Imu");
      const std::uint16_t tf_schema =
          mcap_->AddSchema("tf2_msgs/msg/TFMessage", "ros2msg", msgs::TfMessageDefinitionRos2());
      tf_ = mcap_->AddChannel(tf_schema, kTfStaticTopic, "cdr");
      gt_ = mcap_->AddRos2Topic(kGroundTruthTopic, "geometry_msgs/msg/PoseStamped");
    }
    extrinsic_.header.frame_id = "imu";
    extrinsic_.child_frame_id = "lidar";
    extrinsic_.pose = T_imu_lidar;
  }

  void SetImu(ImuSamples samples) { imu_pending_.assign(samples.begin(), samples.end()); }

  void WriteFrame(const Scan& scan) {
    if (!tf_written_) {
      extrinsic_.header.stamp_ns = scan.start_stamp_ns;
      Write(tf_, scan.start_stamp_ns,
            ros1_ ? msgs::EncodeTfMessageRos1({extrinsic_}) : msgs::EncodeTfMessageCdr({extrinsic_}));
      tf_written_ = true;
    }
    WriteImuUntil(scan.EndStampNs());
    const msgs::PointCloud2 cloud = FromScan(scan, scan.start_stamp_ns, "lidar");
    Write(points_, scan.EndStampNs(), ros1_ ? msgs::ros1::Encode(cloud) : msgs::cdr::Encode(cloud));
  }

  void WriteGroundTruth(const Trajectory& T_world_imu) {
    for (std::size_t i = 0; i < T_world_imu.Size(); ++i) {
      msgs::StampedPose pose;
      pose.header.seq = static_cast<std::uint32_t>(i);
      pose.header.stamp_ns = T_world_imu.stamps_ns[i];
      pose.header.frame_id = "world";
      pose.pose = T_world_imu.poses[i];
      Write(gt_, pose.header.stamp_ns,
            ros1_ ? msgs::ros1::EncodePoseStamped(pose) : msgs::cdr::EncodePoseStamped(pose));
    }
  }

  void Close() {
    WriteImuUntil(std::numeric_limits<TimeNs>::max());
    if (bag_) bag_->Close();
    if (mcap_) mcap_->Close();
  }

 private:
  void WriteImuUntil(TimeNs end_ns) {
    while (!imu_pending_.empty() && imu_pending_.front().stamp_ns <= end_ns) {
      const ImuSample& s = imu_pending_.front();
      msgs::Imu imu;
      imu.header.seq = imu_seq_++;
      imu.header.stamp_ns = s.stamp_ns;
      imu.header.frame_id = "imu";
      imu.orientation_covariance[0] = -1.0;  // REP 145: no orientation estimate
      imu.angular_velocity = s.gyro_rad_s;
      imu.linear_acceleration = s.accel_mps2;
      Write(imu_, s.stamp_ns, ros1_ ? msgs::ros1::Encode(imu) : msgs::cdr::Encode(imu));
      imu_pending_.pop_front();
    }
  }

  void Write(std::uint32_t topic, TimeNs stamp_ns, const std::vector<std::uint8_t>& data) {
    if (bag_) bag_->Write(topic, stamp_ns, data);
    if (mcap_) mcap_->Write(static_cast<std::uint16_t>(topic), stamp_ns, data);
  }

  bool ros1_;
  std::optional<Rosbag1Writer> bag_;
  std::optional<McapWriter> mcap_;
  std::uint32_t points_ = 0, imu_ = 0, tf_ = 0, gt_ = 0;
  msgs::StampedPose extrinsic_;
  bool tf_written_ = false;
  std::deque<ImuSample> imu_pending_;
  std::uint32_t imu_seq_ = 0;
};

LogExportWriter::LogExportWriter(const std::filesystem::path& path, LogExportFormat format,
                                 const Eigen::Isometry3d& T_imu_lidar)
    : impl_(std::make_unique<Impl>(path, format, T_imu_lidar)) {}
LogExportWriter::~LogExportWriter() = default;
void LogExportWriter::SetImu(ImuSamples samples) {
  impl_->SetImu(std::move(samples));
}
void LogExportWriter::WriteFrame(const Scan& scan) {
  impl_->WriteFrame(scan);
}
void LogExportWriter::WriteGroundTruth(const Trajectory& T_world_imu) {
  impl_->WriteGroundTruth(T_world_imu);
}
void LogExportWriter::Close() {
  impl_->Close();
}

}  // namespace pgff::loaders

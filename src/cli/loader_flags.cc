#include "loader_flags.h"

namespace pgff::cli {

void AddLoaderFlags(CLI::App& sub, loaders::LoaderOptions& o) {
  sub.add_option("--point-time-unit", o.point_time_unit,
                 "unit of the per-point time field (PLY/PCD folders, PointCloud2): auto|s|ms|us|ns")
      ->check(CLI::IsMember({"auto", "s", "ms", "us", "ns"}))
      ->capture_default_str();
  sub.add_option("--kitti-raw-imu", o.kitti_raw_imu_axes, "KITTI raw IMU axes: xyz (body) or flu")
      ->check(CLI::IsMember({"xyz", "flu"}))
      ->capture_default_str();
  sub.add_option(
      "--lidar-topic", o.lidar_topic,
      "logs: the LiDAR topic (PointCloud2, VelodyneScan or Ouster packets; default: the only one)");
  sub.add_option("--imu-topic", o.imu_topic,
                 "logs: the IMU topic (sensor_msgs/Imu or Ouster IMU packets; default: the only one; none = "
                 "LiDAR only)");
  sub.add_option("--gt-topic", o.gt_topic,
                 "logs: ground truth from this pose topic (PoseStamped, Odometry, TransformStamped, or "
                 "/tf:PARENT.CHILD; default: /ground_truth when the log has it)");
  sub.add_option("--point-time-field", o.point_time_field,
                 "PointCloud2: the per-point time field (default: detected: time, t, timestamp, offset_time, "
                 "time_stamp, ...)");
  sub.add_option("--calibration", o.calibration_file,
                 "Velodyne: calibration file, VeloView XML or ROS YAML (default: the model's built-in table)")
      ->check(CLI::ExistingFile);
  sub.add_option("--metadata", o.metadata_file,
                 "Ouster pcap: the sensor metadata JSON (default: the .json beside the pcap, same name)")
      ->check(CLI::ExistingFile);
  sub.add_option("--return-mode", o.return_mode, "Velodyne dual-return packets: both|strongest|last")
      ->check(CLI::IsMember({"both", "strongest", "last"}))
      ->capture_default_str();
}

}  // namespace pgff::cli

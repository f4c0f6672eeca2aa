// Opening any supported input as a SequenceSource: format detection by folder layout, the `--frames A:B`
// selection and the options that change what a loader delivers.
//
// Formats (the layout each one is recognised by):
//   sim        manifest.json with "format": "pgff-sim"                          (sim_format.h)
//   kitti      velodyne/*.bin + times.txt, or sequences/NN/ holding them          (kitti.h)
//   kitti-raw  velodyne_points/ + oxts/ (a <drive>_sync folder)                  (kitti_raw.h)
//   nclt       velodyne_sync/ or velodyne_hits.bin (+ ms25.csv, groundtruth*.csv) (nclt.h)
//   nclt-hits  as nclt, but the sweeps are cut from velodyne_hits.bin (per-packet time)
//   ply-dir    a folder of .ply files                                             (point_cloud_folder.h)
//   pcd-dir    a folder of .pcd files
//   bin-dir    a folder of KITTI-style .bin files without the KITTI layout
//   rosbag1    a ROS 1 bag v2.0 file                                              (logs/log_source.h)
//   ros2       a ROS 2 bag: a folder with metadata.yaml and .db3 (sqlite3) or .mcap files, or a .db3 file
//   mcap       an MCAP file
//   velodyne-pcap / ouster-pcap   a pcap of Velodyne (UDP 2368/8308) or Ouster (7502/7503) packets
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

/// Frames [first, end) of a source, positions as the source counts them (Frame::index).
struct FrameRange {
  std::size_t first = 0;
  std::optional<std::size_t> end;  ///< exclusive; nullopt = to the last frame

  /// Parses "A:B", "A:", ":B", ":" or "" (all frames). Throws InputError naming the text when it is not
  /// of that form or when B <= A.
  static FrameRange Parse(std::string_view text);
  bool All() const { return first == 0 && !end; }
  std::string ToString() const;
};

struct LoaderOptions {
  /// KITTI odometry / KITTI raw / bin-dir: synthesize per-point time from the azimuth (kitti.h,
  /// AzimuthTimeOffsets). Off by default: the data has none and a synthesized time is a model.
  bool synthesize_point_time = false;
  /// KITTI raw: which OXTS fields become the IMU sample: "xyz" (ax ay az / wx wy wz, the vehicle-body axes
  /// of the OXTS unit, i.e. the frame whose pose the GT is) or "flu" (af al au / wf wl wu, axes kept
  /// parallel to the earth surface). See kitti_raw.h.
  std::string kitti_raw_imu_axes = "xyz";
  /// PLY / PCD folders: unit of the per-point time field, "auto" (detected, point_cloud_folder.h) or
  /// "s", "ms", "us", "ns".
  std::string point_time_unit = "auto";

  // Logs (ROS 1 / ROS 2 bags, MCAP, pcaps).
  /// The topics to map; empty = automatic (the one topic of each kind); imu_topic "none" = LiDAR only.
  std::string lidar_topic;
  std::string imu_topic;
  /// The ground-truth pose topic (PoseStamped, Odometry, TransformStamped or /tf:PARENT.CHILD); empty = a
  /// pose topic named /ground_truth or /groundtruth when there is one.
  std::string gt_topic;
  /// PointCloud2: the per-point time field to use ("" = detected by name, type and range) and its unit
  /// (point_time_unit applies: "auto" = detected).
  std::string point_time_field;
  /// Velodyne (pcap or VelodyneScan topics): calibration file, VeloView XML or ROS YAML; empty = the
  /// built-in table of the model the packets name.
  std::string calibration_file;
  /// Ouster pcap: the sensor metadata JSON; empty = <pcap name without .pcap>.json beside it.
  std::string metadata_file;
  /// Velodyne dual-return packets: "both" (as the sensor sends them, VeloView's default), "strongest" or
  /// "last".
  std::string return_mode = "both";
};

/// The format names OpenSequence accepts ("auto" first).
const std::vector<std::string>& SequenceFormats();

/// The format of `path` by its layout. Throws InputError listing every layout that was looked for when
/// none matches.
std::string DetectFormat(const std::filesystem::path& path);

/// Opens `path` as `format` ("auto" = DetectFormat) restricted to `range`. A path ending in velodyne_sync/,
/// or in velodyne/ beside a times.txt (formats auto, nclt, kitti), opens the sequence folder above it. Throws
/// InputError for an unknown format, a layout that does not match the format, or a range outside the sequence
/// (when its length is known here; otherwise Next() throws when the stream ends before range.first).
std::unique_ptr<SequenceSource> OpenSequence(const std::filesystem::path& path,
                                             const std::string& format = "auto", const FrameRange& range = {},
                                             const LoaderOptions& options = {});

}  // namespace pgff::loaders

// The IMU (ms25.csv) and ground truth (groundtruth_*.csv) of an NCLT date folder, streamed and turned into
// pgff's frames (nclt.h), shared by the velodyne_sync and velodyne_hits readers.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>

#include "common/streams.h"
#include "pgff/common/csv.h"
#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

class NcltStreams {
 public:
  /// Finds the files (nclt.h lists where) and fills `info`'s IMU, ground truth and extrinsic fields; `info`
  /// must outlive this object (skipped NaN ground-truth rows are reported in its warnings).
  NcltStreams(const std::filesystem::path& dir, SequenceInfo& info);

  /// IMU samples in (previous call, end_ns]; empty without ms25.csv.
  ImuSamples ImuUntil(TimeNs end_ns);
  /// Ground truth (T_world_imu, or T_world_lidar without IMU) at t; nullopt outside its time span.
  std::optional<Eigen::Isometry3d> GroundTruthAt(TimeNs t_ns);

 private:
  std::optional<ImuSample> NextImu();
  std::optional<StampedPose> NextPose();

  SequenceInfo& info_;
  std::unique_ptr<CsvReader> imu_csv_, gt_csv_;
  std::optional<TimeNs> last_imu_, last_gt_;
  std::optional<ImuStream> imu_;
  std::optional<PoseTrack> gt_;
  Eigen::Isometry3d T_body_sensor_ = Eigen::Isometry3d::Identity();  ///< the frame the GT is delivered in
  std::size_t nan_rows_ = 0;
  std::size_t nan_warning_ = 0;  ///< index of the NaN warning in info_.warnings
  std::size_t nan_first_line_ = 0;
};

}  // namespace pgff::loaders

// One interface for every recorded or simulated sequence (DESIGN.md section 3): frames are streamed one
// at a time, never the whole sequence in memory. The pipeline's input (MapSequence); the readers in
// data_loaders implement it (namespace loaders, where they live).
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/imu.h"
#include "pgff/common/scan.h"

namespace pgff::loaders {

struct Frame {
  std::size_t index = 0;  ///< position in the source (before --frames selection)
  Scan scan;              ///< points in the LiDAR frame, per-point time if known
  ImuSamples imu;         ///< IMU samples with stamp in (previous scan end, scan end]
  std::optional<Eigen::Isometry3d> T_world_body_gt;  ///< ground truth at scan end (body = IMU if present)
};

struct SequenceInfo {
  std::string format;  ///< "sim", "kitti", ...
  std::string path;
  std::optional<std::size_t> num_frames;  ///< when known without reading everything
  bool has_imu = false;
  bool has_point_time = false;
  bool has_ground_truth = false;
  std::string lidar_model;  ///< when the source says
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  bool extrinsic_known = false;  ///< T_imu_lidar comes from the source (else the config's)
  /// Where the per-point time came from and in which unit it was found ("float seconds relative to the
  /// scan start, field 'time'", "synthesized from azimuth", ...); empty when there is none.
  std::string point_time_note;
  /// What the ground truth is and in which frames ("T_world_lidar from poses/00.txt, Tr^-1 T Tr").
  std::string ground_truth_note;
  /// Logs and pcaps: which topics / streams were read and why ("lidar: /points (the only PointCloud2 topic)").
  std::vector<std::string> streams;
  /// Things the loader assumed or repaired that a user must know before mapping (fallback stamps, ...).
  std::vector<std::string> warnings;
};

class SequenceSource {
 public:
  virtual ~SequenceSource() = default;
  virtual const SequenceInfo& Info() const = 0;
  /// The next frame, or nullopt after the last. Throws pgff::InputError naming the file, the record and
  /// what was expected when the input is bad; frames returned before stay valid.
  virtual std::optional<Frame> Next() = 0;
};

}  // namespace pgff::loaders

// Time-ordered side streams that a loader hands out per scan: IMU samples (look-ahead of one sample) and
// ground-truth poses interpolated to scan stamps. Both pull from a producer so that a long log is never
// held in memory.
#pragma once

#include <Eigen/Geometry>
#include <exception>
#include <functional>
#include <optional>
#include <string>

#include "pgff/common/imu.h"
#include "pgff/common/time.h"

namespace pgff::loaders {

/// Throws InputError "<where>: stamp ... does not increase (previous ...)" unless stamp > *last; then
/// stores it. `where` names the file and the record.
void RequireIncreasing(std::optional<TimeNs>& last, TimeNs stamp_ns, const std::string& where);

class ImuStream {
 public:
  /// `next` returns the next sample in file order (nullopt at the end) and throws on a bad record.
  using Producer = std::function<std::optional<ImuSample>()>;
  explicit ImuStream(Producer next) : next_(std::move(next)) {}

  /// The samples with stamp <= end_ns not handed out before, i.e. (previous end, end_ns]. A bad record
  /// ends the samples of this call; its error is thrown by the next call.
  ImuSamples TakeUntil(TimeNs end_ns);

 private:
  Producer next_;
  std::optional<ImuSample> pending_;
  bool done_ = false;
  std::exception_ptr error_;
};

struct StampedPose {
  TimeNs stamp_ns = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// Position linear, rotation along the geodesic (slerp): alpha = 0 gives a, 1 gives b; alpha outside
/// [0, 1] extrapolates with the same constant velocity.
Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double alpha);

class PoseTrack {
 public:
  using Producer = std::function<std::optional<StampedPose>()>;
  explicit PoseTrack(Producer next) : next_(std::move(next)) {}

  /// The pose at t interpolated between the samples around it; nullopt outside the track's time span.
  /// Queries come in non-decreasing time order (the track only keeps the current bracket).
  std::optional<Eigen::Isometry3d> At(TimeNs t_ns);

 private:
  Producer next_;
  std::optional<StampedPose> before_, after_;
  bool done_ = false;
};

}  // namespace pgff::loaders

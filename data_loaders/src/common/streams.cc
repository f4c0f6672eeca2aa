#include "common/streams.h"

#include <fmt/format.h>

#include "pgff/common/error.h"
#include "pgff/lie/so3.h"

namespace pgff::loaders {

void RequireIncreasing(std::optional<TimeNs>& last, TimeNs stamp_ns, const std::string& where) {
  if (last && stamp_ns <= *last) {
    throw InputError(
        fmt::format("{}: stamp {:.6f} s does not increase (previous {:.6f} s): expected stamps in time order",
                    where, NsToSeconds(stamp_ns), NsToSeconds(*last)));
  }
  last = stamp_ns;
}

ImuSamples ImuStream::TakeUntil(TimeNs end_ns) {
  if (error_) std::rethrow_exception(error_);
  ImuSamples out;
  while (true) {
    if (!pending_ && !done_) {
      try {
        pending_ = next_();
      } catch (const InputError&) {
        // The bad record's stamp is unknown: deliver this scan's samples read so far and raise the error
        // with the next scan, so that no frame before the bad record is lost.
        error_ = std::current_exception();
        done_ = true;
        break;
      }
      done_ = !pending_;
    }
    if (!pending_ || pending_->stamp_ns > end_ns) break;
    out.push_back(*pending_);
    pending_.reset();
  }
  return out;
}

Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double alpha) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d delta = lie::LogSO3(a.linear().transpose() * b.linear());
  out.linear() = a.linear() * lie::ExpSO3(alpha * delta);
  out.translation() = (1.0 - alpha) * a.translation() + alpha * b.translation();
  return out;
}

std::optional<Eigen::Isometry3d> PoseTrack::At(TimeNs t_ns) {
  while (!after_ || after_->stamp_ns < t_ns) {
    std::optional<StampedPose> next = done_ ? std::nullopt : next_();
    if (!next) {
      done_ = true;
      return std::nullopt;  // beyond the last sample
    }
    before_ = after_;
    after_ = next;
  }
  if (after_->stamp_ns == t_ns) return after_->pose;
  if (!before_ || before_->stamp_ns > t_ns) return std::nullopt;  // before the first sample
  const double alpha = static_cast<double>(t_ns - before_->stamp_ns) /
                       static_cast<double>(after_->stamp_ns - before_->stamp_ns);
  return InterpolatePose(before_->pose, after_->pose, alpha);
}

}  // namespace pgff::loaders

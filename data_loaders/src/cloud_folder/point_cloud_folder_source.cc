// PLY / PCD / KITTI-bin folder reader (point_cloud_folder.h): one file per frame, read when asked for.
#include <fmt/format.h>

#include <algorithm>

#include "cloud_folder/cloud_file.h"
#include "common/file_list.h"
#include "common/partial_read.h"
#include "common/source_base.h"
#include "common/streams.h"
#include "pgff/common/csv.h"
#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/loaders/kitti.h"
#include "pgff/loaders/point_cloud_folder.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

constexpr TimeNs kFallbackPeriodNs = 100'000'000;  // 10 Hz when nothing says when the scans were taken

std::string Extension(const std::string& format) {
  if (format == "ply-dir") return ".ply";
  if (format == "pcd-dir") return ".pcd";
  return ".bin";
}

class PointCloudFolderSource : public SkippableSource {
 public:
  PointCloudFolderSource(const fs::path& dir, const std::string& format, const LoaderOptions& options)
      : dir_(dir), bin_(format == "bin-dir") {
    files_ = ListFiles(dir, Extension(format));
    if (files_.empty())
      throw InputError(fmt::format("{}: no {} files ({})", dir.string(), Extension(format), format));
    info_.format = format;
    info_.path = dir.string();
    info_.num_frames = files_.size();
    SetUpStamps();
    SetUpPointTime(options);
    SetUpImu();
    SetUpGroundTruth();
  }

  const SequenceInfo& Info() const override { return info_; }

  std::optional<Frame> Next() override {
    if (cursor_ >= files_.size()) return std::nullopt;
    Frame frame;
    frame.index = cursor_;
    CloudFile cloud = ReadFile(files_[cursor_]);
    frame.scan = std::move(cloud.scan);
    SetTiming(cursor_, cloud, frame.scan);
    if (imu_) frame.imu = imu_->TakeUntil(frame.scan.EndStampNs());
    frame.T_world_body_gt = GroundTruth(cursor_, frame.scan.EndStampNs());
    ++cursor_;
    return frame;
  }

  // Without a time field the frame times do not need the file; with one, each skipped file is read.
  std::size_t Skip(std::size_t count) override {
    std::size_t skipped = 0;
    for (; skipped < count && cursor_ < files_.size(); ++skipped, ++cursor_) {
      CloudFile cloud;
      if (convention_) cloud = ReadFile(files_[cursor_]);
      SetTiming(cursor_, cloud, cloud.scan);
      if (imu_) imu_->TakeUntil(cloud.scan.EndStampNs());
    }
    return skipped;
  }

 private:
  CloudFile ReadFile(const fs::path& path) {
    if (!bin_) return ReadCloudFile(path);
    CloudFile cloud;
    cloud.scan = ReadKittiBin(path, &read_buffer_);
    return cloud;
  }

  void SetUpStamps() {
    for (const fs::path& f : files_) {
      const std::optional<TimeNs> stamp = StampFromFileName(f);
      if (!stamp) {
        name_stamps_.clear();
        break;
      }
      name_stamps_.push_back(*stamp);
    }
    if (!name_stamps_.empty() && !std::is_sorted(name_stamps_.begin(), name_stamps_.end())) {
      throw InputError(
          fmt::format("{}: the stamps in the file names do not increase in name order", dir_.string()));
    }
    if (name_stamps_.empty() && fs::exists(dir_ / "times.txt")) {
      times_ = ReadPartially(dir_ / "times.txt", [](const fs::path& p) { return pgff::ReadTimes(p); });
    }
    const std::vector<TimeNs>& stamps = name_stamps_.empty() && times_ ? times_->value : name_stamps_;
    period_ns_ = MedianPeriod(stamps).value_or(kFallbackPeriodNs);
  }

  void SetUpPointTime(const LoaderOptions& options) {
    if (!bin_) {
      const CloudFile first = ReadCloudFile(files_.front());
      convention_ =
          DetectPointTimeConvention(first.times, first.time_field, ParseTimeUnit(options.point_time_unit));
    }
    synthesize_ = bin_ && options.synthesize_point_time;
    info_.has_point_time = convention_.has_value() || synthesize_;
    if (convention_) info_.point_time_note = convention_->Describe();
    if (synthesize_)
      info_.point_time_note = "synthesized from azimuth (clockwise spin), one period from the stamp";
    const bool stamps_from_points = convention_ && convention_->absolute;
    if (name_stamps_.empty() && !times_ && !stamps_from_points) {
      info_.warnings.push_back(
          "no stamps in the file names and no times.txt: frames are assumed 10 Hz from t = 0");
    }
  }

  void SetUpImu() {
    if (!fs::exists(dir_ / "imu.csv")) return;
    imu_csv_ = std::make_unique<CsvReader>(
        dir_ / "imu.csv",
        std::vector<std::string>{"stamp_ns", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"});
    imu_.emplace([this]() -> std::optional<ImuSample> {
      if (!imu_csv_->NextRow()) return std::nullopt;
      ImuSample s;
      s.stamp_ns = imu_csv_->Int64(0);
      RequireIncreasing(last_imu_, s.stamp_ns,
                        fmt::format("{}:{}", imu_csv_->path().string(), imu_csv_->line()));
      s.gyro_rad_s = {imu_csv_->Double(1), imu_csv_->Double(2), imu_csv_->Double(3)};
      s.accel_mps2 = {imu_csv_->Double(4), imu_csv_->Double(5), imu_csv_->Double(6)};
      return s;
    });
    info_.has_imu = true;
    if (fs::exists(dir_ / "T_imu_lidar.txt")) info_.T_imu_lidar = ReadMatrix4(dir_ / "T_imu_lidar.txt");
  }

  void SetUpGroundTruth() {
    const auto path = FirstExisting({dir_ / "poses_tum.txt", dir_ / "poses.txt"});
    if (!path) return;
    tum_ = pgff::GuessFormat(*path) == pgff::TrajectoryFormat::kTum;
    gt_ = tum_ ? pgff::ReadTum(*path) : pgff::ReadKitti(*path);
    gt_path_ = *path;
    if (tum_) {
      track_.emplace([this]() -> std::optional<StampedPose> {
        if (gt_cursor_ >= gt_.Size()) return std::nullopt;
        const std::size_t k = gt_cursor_++;
        return StampedPose{gt_.stamps_ns[k], gt_.poses[k]};
      });
    }
    info_.has_ground_truth = true;
    info_.ground_truth_note =
        fmt::format("{}: T_world_body as given ({})", path->string(),
                    tum_ ? "TUM, interpolated to the sweep end" : "KITTI, line k = scan k");
  }

  TimeNs StampOf(std::size_t k) const {
    if (!name_stamps_.empty()) return name_stamps_[k];
    if (!times_) return static_cast<TimeNs>(k) * kFallbackPeriodNs;
    if (k < times_->value.size()) return times_->value[k];
    if (!times_->error.empty()) throw InputError(times_->error);
    throw InputError(fmt::format("{}: has {} stamps, expected one for {} (line {})",
                                 (dir_ / "times.txt").string(), times_->value.size(), files_[k].string(),
                                 k + 1));
  }

  void SetTiming(std::size_t k, const CloudFile& cloud, Scan& scan) const {
    scan.start_stamp_ns = StampOf(k);
    if (synthesize_) {
      scan.duration_s = NsToSeconds(period_ns_);
      scan.time_offset_s = AzimuthTimeOffsets(scan.points_lidar, scan.duration_s);
    }
    if (!convention_ || cloud.times.empty()) return;
    const double f = convention_->SecondsPerUnit();
    const auto [min_it, max_it] = std::minmax_element(cloud.times.begin(), cloud.times.end());
    const double min_s = *min_it * f;
    const std::optional<TimeNs> min_ns = CheckedSecondsToNs(min_s);
    if (!min_ns || !(std::abs(*max_it * f - min_s) <= kMaxAbsStampSeconds)) {
      throw InputError(
          fmt::format("{}: per-point '{}' values {} .. {} are not stamps pgff can hold "
                      "(beyond {:.0f} s or not finite)",
                      files_[k].string(), cloud.time_field, *min_it, *max_it, kMaxAbsStampSeconds));
    }
    scan.start_stamp_ns = convention_->absolute ? *min_ns : scan.start_stamp_ns + *min_ns;
    scan.duration_s = *max_it * f - min_s;
    scan.time_offset_s.resize(cloud.times.size());
    for (std::size_t i = 0; i < cloud.times.size(); ++i) {
      scan.time_offset_s[i] = static_cast<float>(cloud.times[i] * f - min_s);
    }
  }

  std::optional<Eigen::Isometry3d> GroundTruth(std::size_t k, TimeNs end_ns) {
    if (!info_.has_ground_truth) return std::nullopt;
    if (tum_) return track_->At(end_ns);
    if (k >= gt_.Size()) {
      throw InputError(fmt::format("{}: {} poses, expected one for {} (line {})", gt_path_.string(),
                                   gt_.Size(), files_[k].string(), k + 1));
    }
    return gt_.poses[k];
  }

  fs::path dir_;
  bool bin_ = false, synthesize_ = false, tum_ = false;
  SequenceInfo info_;
  std::vector<fs::path> files_;
  std::vector<TimeNs> name_stamps_;
  std::optional<PartialRead<std::vector<TimeNs>>> times_;
  TimeNs period_ns_ = kFallbackPeriodNs;
  std::optional<PointTimeConvention> convention_;
  std::unique_ptr<CsvReader> imu_csv_;
  std::optional<TimeNs> last_imu_;
  std::optional<ImuStream> imu_;
  Trajectory gt_;
  fs::path gt_path_;
  std::size_t gt_cursor_ = 0, cursor_ = 0;
  std::optional<PoseTrack> track_;
  std::vector<float> read_buffer_;
};

}  // namespace

std::unique_ptr<SequenceSource> OpenPointCloudFolder(const fs::path& dir, const std::string& format,
                                                     const LoaderOptions& options) {
  return std::make_unique<PointCloudFolderSource>(dir, format, options);
}

}  // namespace pgff::loaders

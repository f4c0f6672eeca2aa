// KITTI raw reader (kitti_raw.h): scans and OXTS packets one file at a time; the stamp files up front
// (a few kB), keeping the stamps before a bad line.
#include <fmt/format.h>

#include "common/file_list.h"
#include "common/partial_read.h"
#include "common/source_base.h"
#include "common/streams.h"
#include "pgff/common/error.h"
#include "pgff/common/text_table.h"
#include "pgff/loaders/kitti.h"
#include "pgff/loaders/kitti_raw.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

// All stamps of a KITTI raw timestamps file; on a bad line the ones before it and the error.
PartialRead<std::vector<TimeNs>> ReadStamps(const fs::path& path) {
  PartialRead<std::vector<TimeNs>> out;
  TextTable table(path, 2, "YYYY-MM-DD HH:MM:SS.fraction");
  std::optional<TimeNs> last;
  try {
    while (table.Next()) {
      const std::string text = fmt::format("{} {}", table.Field(0), table.Field(1));
      const std::optional<TimeNs> stamp = ParseKittiRawStamp(text);
      if (!stamp) table.Fail(fmt::format("expected a date 'YYYY-MM-DD HH:MM:SS.fraction', found '{}'", text));
      RequireIncreasing(last, *stamp, fmt::format("{}:{}", path.string(), table.line()));
      out.value.push_back(*stamp);
    }
  } catch (const InputError& e) {
    out.error = e.what();
  }
  return out;
}

TimeNs StampAt(const PartialRead<std::vector<TimeNs>>& stamps, std::size_t k, const fs::path& file,
               const fs::path& of) {
  if (k < stamps.value.size()) return stamps.value[k];
  if (!stamps.error.empty()) throw InputError(stamps.error);
  throw InputError(fmt::format("{}: has {} stamps, expected one for {} (line {})", file.string(),
                               stamps.value.size(), of.string(), k + 1));
}

class KittiRawSource : public SkippableSource {
 public:
  KittiRawSource(const fs::path& dir, const LoaderOptions& options) : dir_(dir) {
    if (options.kitti_raw_imu_axes != "xyz" && options.kitti_raw_imu_axes != "flu") {
      throw InputError(
          fmt::format("kitti_raw_imu_axes: expected xyz or flu, found '{}'", options.kitti_raw_imu_axes));
    }
    use_flu_ = options.kitti_raw_imu_axes == "flu";
    synthesize_ = options.synthesize_point_time;
    const fs::path velo = dir_ / "velodyne_points";
    scans_ = ListFiles(velo / "data", ".bin");
    start_ = ReadStamps(RequireFile(velo / "timestamps_start.txt", "sweep start stamps"));
    end_ = ReadStamps(RequireFile(velo / "timestamps_end.txt", "sweep end stamps"));
    oxts_files_ = ListFiles(dir_ / "oxts" / "data", ".txt");
    oxts_stamps_ = ReadStamps(RequireFile(dir_ / "oxts" / "timestamps.txt", "OXTS packet stamps"));
    SetUpInfo();
    SetUpOxts();
  }

  const SequenceInfo& Info() const override { return info_; }

  std::optional<Frame> Next() override {
    if (cursor_ >= scans_.size()) return std::nullopt;
    Frame frame;
    frame.index = cursor_;
    frame.scan = ReadKittiBin(scans_[cursor_], &read_buffer_);
    SetTiming(cursor_, frame.scan);
    if (synthesize_)
      frame.scan.time_offset_s = AzimuthTimeOffsets(frame.scan.points_lidar, frame.scan.duration_s);
    frame.imu = imu_->TakeUntil(frame.scan.EndStampNs());
    frame.T_world_body_gt = gt_->At(frame.scan.EndStampNs());
    ++cursor_;
    return frame;
  }

  std::size_t Skip(std::size_t count) override {
    std::size_t skipped = 0;
    for (; skipped < count && cursor_ < scans_.size(); ++skipped, ++cursor_) {
      Scan timing_only;
      SetTiming(cursor_, timing_only);
      imu_->TakeUntil(timing_only.EndStampNs());
    }
    return skipped;
  }

 private:
  static fs::path RequireFile(const fs::path& path, const char* what) {
    if (!fs::exists(path))
      throw InputError(fmt::format("{}: missing: KITTI raw needs the {} here", path.string(), what));
    return path;
  }

  void SetUpInfo() {
    info_.format = "kitti-raw";
    info_.path = dir_.string();
    info_.num_frames = scans_.size();
    info_.lidar_model = "hdl64";
    info_.has_imu = true;
    info_.has_ground_truth = true;
    info_.has_point_time = synthesize_;
    if (synthesize_)
      info_.point_time_note = "synthesized from azimuth (clockwise spin) over timestamps_start..end";
    info_.ground_truth_note =
        "T_world_imu from OXTS GPS/INS (devkit Mercator projection, relative to the first "
        "packet), interpolated to the sweep end";
    const fs::path calib = dir_.parent_path() / "calib_imu_to_velo.txt";
    if (fs::exists(calib)) {
      info_.T_imu_lidar = ReadKittiRigidCalib(calib).inverse();
    } else {
      info_.warnings.push_back(fmt::format("{} missing: T_imu_lidar taken as identity", calib.string()));
    }
  }

  void SetUpOxts() {
    if (oxts_files_.empty())
      throw InputError(fmt::format("{}: no OXTS packets (*.txt)", (dir_ / "oxts" / "data").string()));
    const OxtsPacket first = ReadOxtsFile(oxts_files_.front());
    scale_ = MercatorScale(first.lat_deg);
    T_first_inv_ = OxtsPoseMercator(first, scale_).inverse();
    imu_.emplace([this]() -> std::optional<ImuSample> {
      if (imu_cursor_ >= oxts_files_.size()) return std::nullopt;
      const std::size_t k = imu_cursor_++;
      const OxtsPacket p = ReadOxtsFile(oxts_files_[k]);
      ImuSample s;
      s.stamp_ns = StampAt(oxts_stamps_, k, dir_ / "oxts" / "timestamps.txt", oxts_files_[k]);
      s.accel_mps2 = use_flu_ ? p.accel_flu : p.accel_xyz;
      s.gyro_rad_s = use_flu_ ? p.gyro_flu : p.gyro_xyz;
      return s;
    });
    gt_.emplace([this]() -> std::optional<StampedPose> {
      if (gt_cursor_ >= oxts_files_.size()) return std::nullopt;
      const std::size_t k = gt_cursor_++;
      const TimeNs stamp = StampAt(oxts_stamps_, k, dir_ / "oxts" / "timestamps.txt", oxts_files_[k]);
      return StampedPose{stamp, T_first_inv_ * OxtsPoseMercator(ReadOxtsFile(oxts_files_[k]), scale_)};
    });
  }

  void SetTiming(std::size_t k, Scan& scan) const {
    const fs::path velo = dir_ / "velodyne_points";
    const TimeNs start = StampAt(start_, k, velo / "timestamps_start.txt", scans_[k]);
    const TimeNs end = StampAt(end_, k, velo / "timestamps_end.txt", scans_[k]);
    if (end < start) {
      throw InputError(fmt::format("{}:{}: sweep end before its start ({})",
                                   (velo / "timestamps_end.txt").string(), k + 1, scans_[k].string()));
    }
    scan.start_stamp_ns = start;
    scan.duration_s = NsToSeconds(end - start);
  }

  fs::path dir_;
  SequenceInfo info_;
  bool use_flu_ = false, synthesize_ = false;
  std::vector<fs::path> scans_, oxts_files_;
  PartialRead<std::vector<TimeNs>> start_, end_, oxts_stamps_;
  double scale_ = 1.0;
  Eigen::Isometry3d T_first_inv_ = Eigen::Isometry3d::Identity();
  std::size_t imu_cursor_ = 0, gt_cursor_ = 0, cursor_ = 0;
  std::optional<ImuStream> imu_;
  std::optional<PoseTrack> gt_;
  std::vector<float> read_buffer_;
};

}  // namespace

std::unique_ptr<SequenceSource> OpenKittiRaw(const fs::path& path, const LoaderOptions& options) {
  return std::make_unique<KittiRawSource>(path, options);
}

}  // namespace pgff::loaders

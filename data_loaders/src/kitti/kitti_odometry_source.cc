// KITTI odometry reader (kitti.h): one velodyne/*.bin per frame, read when the frame is asked for; the
// small tables (times, poses) up front, with frames before a bad line still delivered (partial_read.h).
#include <fmt/format.h>

#include "common/binary_io.h"
#include "common/file_list.h"
#include "common/partial_read.h"
#include "common/source_base.h"
#include "common/streams.h"
#include "pgff/common/error.h"
#include "pgff/common/text_table.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/loaders/kitti.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

constexpr TimeNs kDefaultPeriodNs = 100'000'000;  // 10 Hz, only when times.txt has a single stamp

fs::path ResolveSequenceDir(const fs::path& path) {
  if (fs::is_directory(path / "velodyne")) return path;
  std::vector<fs::path> found;
  std::error_code ec;
  for (fs::directory_iterator it(path / "sequences", ec), end; !ec && it != end; it.increment(ec)) {
    if (fs::is_directory(it->path() / "velodyne")) found.push_back(it->path());
  }
  if (found.size() == 1) return found.front();
  if (found.empty()) {
    throw InputError(
        fmt::format("{}: not a KITTI odometry sequence: expected velodyne/*.bin + times.txt here or "
                    "in sequences/NN/",
                    path.string()));
  }
  throw InputError(fmt::format("{}: {} sequences in sequences/: pass one of them, e.g. {}", path.string(),
                               found.size(), found.front().string()));
}

std::optional<ImuSample> ReadImuLine(TextTable& table, std::optional<TimeNs>& last) {
  if (!table.Next()) return std::nullopt;
  const std::optional<TimeNs> stamp = ParseSecondsToNs(table.Field(0));
  if (!stamp) table.Fail(fmt::format("expected a stamp in s, found '{}'", table.Field(0)));
  RequireIncreasing(last, *stamp, fmt::format("{}:{}", table.path().string(), table.line()));
  ImuSample s;
  s.stamp_ns = *stamp;
  s.gyro_rad_s = {table.Number(1), table.Number(2), table.Number(3)};
  s.accel_mps2 = {table.Number(4), table.Number(5), table.Number(6)};
  return s;
}

class KittiOdometrySource : public SkippableSource {
 public:
  KittiOdometrySource(const fs::path& path, const LoaderOptions& options) : dir_(ResolveSequenceDir(path)) {
    scans_ = ListFiles(dir_ / "velodyne", ".bin");
    sim_export_ = fs::is_directory(dir_ / "velodyne_times") || fs::exists(dir_ / "imu.txt");
    info_.format = "kitti";
    info_.path = dir_.string();
    info_.num_frames = scans_.size();
    info_.lidar_model = sim_export_ ? "" : "hdl64";
    ReadTimes();
    SetUpPointTime(options);
    SetUpImu();
    SetUpGroundTruth();
  }

  const SequenceInfo& Info() const override { return info_; }

  std::optional<Frame> Next() override {
    if (cursor_ >= scans_.size()) return std::nullopt;
    const std::size_t k = cursor_;
    Frame frame;
    frame.index = k;
    frame.scan = ReadKittiBin(scans_[k], &read_buffer_);
    SetTiming(k, frame.scan);
    if (read_times_) frame.scan.time_offset_s = ReadPointTimes(k, frame.scan.Size());
    if (synthesize_)
      frame.scan.time_offset_s = AzimuthTimeOffsets(frame.scan.points_lidar, frame.scan.duration_s);
    if (imu_) frame.imu = imu_->TakeUntil(frame.scan.EndStampNs());
    if (poses_) frame.T_world_body_gt = GroundTruth(k, frame.scan.EndStampNs());
    ++cursor_;
    return frame;
  }

  std::size_t Skip(std::size_t count) override {
    std::size_t skipped = 0;
    for (; skipped < count && cursor_ < scans_.size(); ++skipped, ++cursor_) {
      Scan timing_only;
      SetTiming(cursor_, timing_only);
      if (imu_) imu_->TakeUntil(timing_only.EndStampNs());
    }
    return skipped;
  }

 private:
  void ReadTimes() {
    const fs::path times_path = dir_ / "times.txt";
    if (!fs::exists(times_path)) {
      throw InputError(
          fmt::format("{}: missing: KITTI odometry needs one stamp in seconds per scan (line k = scan k)",
                      times_path.string()));
    }
    times_ = ReadPartially(times_path, [](const fs::path& p) { return pgff::ReadTimes(p); });
    period_ns_ = MedianPeriod(times_.value).value_or(kDefaultPeriodNs);
  }

  void SetUpPointTime(const LoaderOptions& options) {
    read_times_ = fs::is_directory(dir_ / "velodyne_times");
    synthesize_ = !read_times_ && options.synthesize_point_time;
    info_.has_point_time = read_times_ || synthesize_;
    if (read_times_)
      info_.point_time_note = "float32 s from the sweep start, velodyne_times/*.bin (simulator export)";
    if (synthesize_) {
      info_.point_time_note = fmt::format(
          "synthesized from azimuth, clockwise spin, sweep {:.4f} s centred on the "
          "times.txt stamp",
          NsToSeconds(period_ns_));
    }
  }

  void SetUpImu() {
    const fs::path imu_path = dir_ / "imu.txt";
    if (!fs::exists(imu_path)) return;
    info_.has_imu = true;
    if (fs::exists(dir_ / "T_imu_lidar.txt")) {
      info_.T_imu_lidar = ReadMatrix4(dir_ / "T_imu_lidar.txt");
    } else {
      info_.warnings.push_back("imu.txt without T_imu_lidar.txt: the extrinsic is taken as identity");
    }
    imu_table_ = std::make_unique<TextTable>(imu_path, 7, "t wx wy wz ax ay az");
    imu_.emplace([this] { return ReadImuLine(*imu_table_, last_imu_stamp_); });
  }

  void SetUpGroundTruth() {
    const std::string name = dir_.filename().string();
    const auto path =
        FirstExisting({dir_ / "poses.txt", dir_.parent_path().parent_path() / "poses" / (name + ".txt")});
    if (!path) return;
    poses_ = ReadPartially(*path, [](const fs::path& p) { return pgff::ReadKitti(p); });
    if (!sim_export_) Tr_ = ReadKittiCalibTr(dir_ / "calib.txt");
    info_.has_ground_truth = true;
    info_.ground_truth_note =
        sim_export_
            ? fmt::format("{}: LiDAR poses at the sweep end (simulator export){}", path->string(),
                          info_.has_imu ? ", delivered as T_world_imu" : "")
            : fmt::format("{}: camera poses turned into T_lidar0_lidar = Tr^-1 T Tr (Tr from calib.txt)",
                          path->string());
  }

  TimeNs StampOf(std::size_t k) const {
    const std::size_t line = static_cast<std::size_t>(FileNumber(k));
    if (line < times_.value.size()) return times_.value[line];
    if (!times_.error.empty()) throw InputError(times_.error);
    throw InputError(fmt::format("{}: has {} stamps, expected one for {} (line {})",
                                 (dir_ / "times.txt").string(), times_.value.size(), scans_[k].string(),
                                 line + 1));
  }

  std::int64_t FileNumber(std::size_t k) const {
    const std::optional<std::int64_t> number = NumericStem(scans_[k]);
    if (!number)
      throw InputError(
          fmt::format("{}: expected a numeric name NNNNNN.bin (the frame number)", scans_[k].string()));
    return *number;
  }

  // Real KITTI stamps mark the forward-facing moment, the middle of a sweep; the simulator's mark its start.
  void SetTiming(std::size_t k, Scan& scan) const {
    const TimeNs stamp = StampOf(k);
    const bool has_sweep = read_times_ || synthesize_;
    scan.start_stamp_ns = (synthesize_ && !sim_export_) ? stamp - period_ns_ / 2 : stamp;
    scan.duration_s = has_sweep || sim_export_ ? NsToSeconds(period_ns_) : 0.0;
  }

  std::vector<float> ReadPointTimes(std::size_t k, std::size_t points) const {
    const fs::path path = dir_ / "velodyne_times" / scans_[k].filename();
    const std::vector<char> bytes = ReadFileBytes(path);
    CheckWholeRecords(path, bytes.size(), sizeof(float), "float32 time offset in s");
    if (bytes.size() / sizeof(float) != points) {
      throw InputError(fmt::format("{}: {} per-point times, expected {} (the points of {})", path.string(),
                                   bytes.size() / sizeof(float), points, scans_[k].string()));
    }
    std::vector<float> times(points);
    std::memcpy(times.data(), bytes.data(), bytes.size());
    return times;
  }

  Eigen::Isometry3d PoseAt(std::size_t line, const fs::path& scan) const {
    if (line >= poses_->value.Size()) {
      if (!poses_->error.empty()) throw InputError(poses_->error);
      throw InputError(fmt::format("ground truth: {} poses, expected one for {} (line {})",
                                   poses_->value.Size(), scan.string(), line + 1));
    }
    const Eigen::Isometry3d& T = poses_->value.poses[line];
    if (sim_export_) return info_.has_imu ? T * info_.T_imu_lidar.inverse() : T;
    return Tr_.inverse() * T * Tr_;
  }

  Eigen::Isometry3d GroundTruth(std::size_t k, TimeNs end_ns) const {
    const std::size_t line = static_cast<std::size_t>(FileNumber(k));
    if (!synthesize_ || sim_export_) return PoseAt(line, scans_[k]);
    // The sweep end lies half a period after the stamp of pose `line`: interpolate towards the next pose
    // (or extrapolate from the previous one at the end of the sequence).
    const bool has_next = line + 1 < poses_->value.Size() && line + 1 < times_.value.size();
    const std::size_t a = has_next || line == 0 ? line : line - 1;
    const std::size_t b = a + 1;
    if (b >= poses_->value.Size() || b >= times_.value.size()) return PoseAt(line, scans_[k]);
    const double alpha = static_cast<double>(end_ns - times_.value[a]) /
                         static_cast<double>(times_.value[b] - times_.value[a]);
    return InterpolatePose(PoseAt(a, scans_[k]), PoseAt(b, scans_[k]), alpha);
  }

  fs::path dir_;
  SequenceInfo info_;
  std::vector<fs::path> scans_;
  bool sim_export_ = false, read_times_ = false, synthesize_ = false;
  PartialRead<std::vector<TimeNs>> times_;
  TimeNs period_ns_ = kDefaultPeriodNs;
  std::optional<PartialRead<Trajectory>> poses_;
  Eigen::Isometry3d Tr_ = Eigen::Isometry3d::Identity();
  std::unique_ptr<TextTable> imu_table_;
  std::optional<TimeNs> last_imu_stamp_;
  std::optional<ImuStream> imu_;
  std::size_t cursor_ = 0;
  std::vector<float> read_buffer_;
};

}  // namespace

std::unique_ptr<SequenceSource> OpenKittiOdometry(const fs::path& path, const LoaderOptions& options) {
  return std::make_unique<KittiOdometrySource>(path, options);
}

}  // namespace pgff::loaders

#include "nclt/nclt_streams.h"

#include <fmt/format.h>

#include <cmath>

#include "common/file_list.h"
#include "pgff/common/error.h"
#include "pgff/loaders/nclt.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

std::optional<fs::path> FindGroundTruth(const fs::path& dir, const std::string& date) {
  const std::string name = "groundtruth_" + date + ".csv";
  const fs::path up = dir.parent_path();
  std::vector<fs::path> candidates = {dir / "groundtruth.csv", dir / name, up / "ground_truth" / name,
                                      up.parent_path() / "ground_truth" / name, up / name};
  if (const auto found = FirstExisting(candidates)) return found;
  for (const fs::path& p : ListFiles(dir, ".csv")) {
    if (p.filename().string().rfind("groundtruth_", 0) == 0) return p;
  }
  return std::nullopt;
}

// An NCLT utime column (microseconds) as nanoseconds; out of int64 range is an input error.
TimeNs MicrosecondsField(const CsvReader& csv) {
  const std::optional<TimeNs> ns = CheckedMicrosecondsToNs(csv.Int64(0));
  if (!ns) {
    throw InputError(fmt::format("{}:{}: utime {} us is beyond {:.0f} s", csv.path().string(), csv.line(),
                                 csv.Int64(0), kMaxAbsStampSeconds));
  }
  return *ns;
}

}  // namespace

NcltStreams::NcltStreams(const fs::path& dir, SequenceInfo& info) : info_(info) {
  const std::string date = fs::absolute(dir).lexically_normal().filename().string();
  const fs::path up = dir.parent_path();
  if (const auto ms25 = FirstExisting({dir / "ms25.csv", up / "sensor_data" / date / "ms25.csv",
                                       up.parent_path() / "sensor_data" / date / "ms25.csv"})) {
    imu_csv_ =
        std::make_unique<CsvReader>(*ms25,
                                    std::vector<std::string>{"utime", "mag_x", "mag_y", "mag_z", "accel_x",
                                                             "accel_y", "accel_z", "rot_r", "rot_p", "rot_h"},
                                    CsvHeader::kNone);
    imu_.emplace([this] { return NextImu(); });
    info_.has_imu = true;
    info_.T_imu_lidar = NcltImuLidar();
  }
  T_body_sensor_ = info_.has_imu ? NcltBodyMs25() : NcltBodyVelodyne();
  if (const auto gt = FindGroundTruth(dir, date)) {
    gt_csv_ = std::make_unique<CsvReader>(
        *gt, std::vector<std::string>{"utime", "x", "y", "z", "roll", "pitch", "heading"}, CsvHeader::kNone);
    gt_.emplace([this] { return NextPose(); });
    info_.has_ground_truth = true;
    info_.ground_truth_note = fmt::format(
        "{}: NCLT body poses, delivered as F T_world_body T_body_{} F (z up), "
        "interpolated to the sweep end",
        gt->string(), info_.has_imu ? "ms25" : "velodyne");
  }
}

ImuSamples NcltStreams::ImuUntil(TimeNs end_ns) {
  return imu_ ? imu_->TakeUntil(end_ns) : ImuSamples{};
}

// The body trajectory is interpolated first and the extrinsic applied after: interpolating the sensor's
// poses directly would bend the lever arm between rows.
std::optional<Eigen::Isometry3d> NcltStreams::GroundTruthAt(TimeNs t_ns) {
  const std::optional<Eigen::Isometry3d> T_world_body = gt_ ? gt_->At(t_ns) : std::nullopt;
  if (!T_world_body) return std::nullopt;
  return NcltToPgff(*T_world_body * T_body_sensor_);
}

std::optional<ImuSample> NcltStreams::NextImu() {
  if (!imu_csv_->NextRow()) return std::nullopt;
  ImuSample s;
  s.stamp_ns = MicrosecondsField(*imu_csv_);
  RequireIncreasing(last_imu_, s.stamp_ns, fmt::format("{}:{}", imu_csv_->path().string(), imu_csv_->line()));
  const Eigen::Matrix3d F = NcltFlip();
  s.accel_mps2 = F * Eigen::Vector3d(imu_csv_->Double(4), imu_csv_->Double(5), imu_csv_->Double(6));
  s.gyro_rad_s = F * Eigen::Vector3d(imu_csv_->Double(7), imu_csv_->Double(8), imu_csv_->Double(9));
  return s;
}

std::optional<StampedPose> NcltStreams::NextPose() {
  while (gt_csv_->NextRow()) {
    double v[6];
    bool has_nan = false;
    for (int i = 0; i < 6; ++i) {
      v[i] = gt_csv_->DoubleOrNan(static_cast<std::size_t>(i + 1));
      has_nan = has_nan || std::isnan(v[i]);
    }
    if (has_nan) {
      if (nan_rows_++ == 0) {
        nan_warning_ = info_.warnings.size();
        nan_first_line_ = gt_csv_->line();
        info_.warnings.emplace_back();
      }
      info_.warnings[nan_warning_] =
          fmt::format("{}: {} ground-truth rows with NaN skipped (first at line {})",
                      gt_csv_->path().string(), nan_rows_, nan_first_line_);
      continue;
    }
    StampedPose pose;
    pose.stamp_ns = MicrosecondsField(*gt_csv_);
    RequireIncreasing(last_gt_, pose.stamp_ns,
                      fmt::format("{}:{}", gt_csv_->path().string(), gt_csv_->line()));
    pose.pose = SscToIsometry(v[0], v[1], v[2], v[3], v[4], v[5]);
    return pose;
  }
  return std::nullopt;
}

}  // namespace pgff::loaders

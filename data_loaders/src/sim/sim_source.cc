// Reader of the sim format (see sim_format.h), streaming one scan file at a time and the IMU csv with a
// one-sample look-ahead.
#include <fmt/format.h>

#include <optional>

#include "pgff/common/csv.h"
#include "pgff/common/error.h"
#include "pgff/common/input_file.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/loaders/sim_format.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

/// What the reader takes from manifest.json.
struct Manifest {
  std::size_t num_frames = 0;
  std::string lidar_model;
  std::optional<Eigen::Isometry3d> T_imu_lidar;
};

Eigen::Isometry3d ReadTransform(const nlohmann::json& value, const fs::path& path) {
  if (!value.is_array() || value.size() != 16) {
    throw InputError(fmt::format("{}: T_imu_lidar must be 16 numbers (row-major 4x4)", path.string()));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = value[4 * r + c].get<double>();
  }
  return T;
}

// A manifest is a few kB; a larger file is not one (and nlohmann would hold all of it).
constexpr std::uintmax_t kMaxManifestBytes = 16u << 20;

Manifest ReadManifest(const fs::path& dir) {
  const fs::path path = dir / "manifest.json";
  if (fs::exists(path)) RequireFileAtMost(path, kMaxManifestBytes, "a pgff-sim manifest");
  std::ifstream in(path);
  if (!in) {
    throw InputError(fmt::format(
        "{}: missing: not a finished pgff-sim folder (was the simulation interrupted?)", path.string()));
  }
  // Any key of the wrong type (a string where a number belongs, ...) is nlohmann's type_error: bad input.
  try {
    nlohmann::json json;
    in >> json;
    if (!json.is_object() || json.value("format", "") != "pgff-sim") {
      throw InputError(fmt::format("{}: expected \"format\": \"pgff-sim\"", path.string()));
    }
    if (json.value("version", 0) != kSimFormatVersion) {
      throw InputError(fmt::format("{}: format version {} is not supported (this pgff reads {})", path.string(),
                                   json.value("version", 0), kSimFormatVersion));
    }
    Manifest manifest;
    manifest.num_frames = json.at("num_frames").get<std::size_t>();
    manifest.lidar_model = json.value("lidar_model", "");
    if (json.contains("T_imu_lidar")) manifest.T_imu_lidar = ReadTransform(json["T_imu_lidar"], path);
    return manifest;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not a valid pgff-sim manifest: {}", path.string(), e.what()));
  }
}

class SimSource : public SequenceSource {
 public:
  explicit SimSource(const fs::path& dir)
      : dir_(dir), frames_(dir / "frames.csv", {"index", "start_stamp_ns", "end_stamp_ns", "num_points"}) {
    const Manifest manifest = ReadManifest(dir);
    info_.format = "sim";
    info_.path = dir.string();
    info_.num_frames = manifest.num_frames;
    info_.has_point_time = true;
    info_.point_time_note = "float32 s from the sweep start (sim format)";
    info_.lidar_model = manifest.lidar_model;
    info_.T_imu_lidar = manifest.T_imu_lidar.value_or(Eigen::Isometry3d::Identity());
    info_.extrinsic_known = manifest.T_imu_lidar.has_value();
    if (fs::exists(dir / "imu.csv")) {
      imu_.emplace(dir / "imu.csv", std::vector<std::string>{"stamp_ns", "gyro_x", "gyro_y", "gyro_z",
                                                             "accel_x", "accel_y", "accel_z"});
      info_.has_imu = true;
    }
    if (fs::exists(dir / "gt_scan_end_tum.txt")) {
      gt_ = pgff::ReadTum(dir / "gt_scan_end_tum.txt");
      info_.has_ground_truth = true;
      info_.ground_truth_note = "gt_scan_end_tum.txt: true T_world_imu at each sweep end";
    }
  }

  const SequenceInfo& Info() const override { return info_; }

  std::optional<Frame> Next() override {
    if (!frames_.NextRow()) return std::nullopt;
    Frame frame;
    frame.index = frames_.Index(0);
    const TimeNs start = frames_.Int64(1), end = frames_.Int64(2);
    const std::size_t expected_points = frames_.Index(3);
    const fs::path scan_path = dir_ / "scans" / fmt::format("{:06d}.bin", frame.index);
    frame.scan = ReadSimScan(scan_path);
    if (frame.scan.Size() != expected_points) {
      throw InputError(fmt::format("{}: {} points, frames.csv line {} says {}", scan_path.string(),
                                   frame.scan.Size(), frames_.line(), expected_points));
    }
    frame.scan.start_stamp_ns = start;
    frame.scan.duration_s = NsToSeconds(end - start);
    if (imu_) frame.imu = ReadImuUntil(end);
    if (gt_) frame.T_world_body_gt = GroundTruthAt(end, scan_path);
    return frame;
  }

 private:
  ImuSamples ReadImuUntil(TimeNs end_ns) {
    ImuSamples out;
    while (true) {
      if (!pending_) {
        if (!imu_->NextRow()) break;
        ImuSample s;
        s.stamp_ns = imu_->Int64(0);
        s.gyro_rad_s = {imu_->Double(1), imu_->Double(2), imu_->Double(3)};
        s.accel_mps2 = {imu_->Double(4), imu_->Double(5), imu_->Double(6)};
        if (last_imu_stamp_ && s.stamp_ns <= *last_imu_stamp_) {
          throw InputError(fmt::format("{}:{}: IMU stamp {} ns does not increase (previous {} ns)",
                                       imu_->path().string(), imu_->line(), s.stamp_ns, *last_imu_stamp_));
        }
        last_imu_stamp_ = s.stamp_ns;
        pending_ = s;
      }
      if (pending_->stamp_ns > end_ns) break;
      out.push_back(*pending_);
      pending_.reset();
    }
    return out;
  }

  Eigen::Isometry3d GroundTruthAt(TimeNs end_ns, const fs::path& scan_path) {
    while (gt_cursor_ < gt_->Size() && gt_->stamps_ns[gt_cursor_] < end_ns) ++gt_cursor_;
    if (gt_cursor_ >= gt_->Size() || gt_->stamps_ns[gt_cursor_] != end_ns) {
      throw InputError(fmt::format("{}: no ground-truth pose at the scan end stamp {} ns of {}",
                                   (dir_ / "gt_scan_end_tum.txt").string(), end_ns, scan_path.string()));
    }
    return gt_->poses[gt_cursor_];
  }

  fs::path dir_;
  SequenceInfo info_;
  CsvReader frames_;
  std::optional<CsvReader> imu_;
  std::optional<ImuSample> pending_;
  std::optional<TimeNs> last_imu_stamp_;
  std::optional<Trajectory> gt_;
  std::size_t gt_cursor_ = 0;
};

}  // namespace

std::unique_ptr<SequenceSource> OpenSimSequence(const fs::path& dir) {
  return std::make_unique<SimSource>(dir);
}

}  // namespace pgff::loaders

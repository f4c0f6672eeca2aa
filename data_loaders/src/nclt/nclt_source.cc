// NCLT readers (nclt.h): velodyne_sync (one file per sweep) and velodyne_hits.bin (sweeps cut from the
// packet stream), both with the ms25 IMU and the interpolated ground truth of NcltStreams.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/file_list.h"
#include "common/source_base.h"
#include "nclt/nclt_streams.h"
#include "pgff/common/error.h"
#include "pgff/loaders/nclt.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

constexpr TimeNs kHdl32PeriodNs = 100'000'000;  // 10 Hz, when there is a single file

void FlipToPgff(std::vector<Eigen::Vector3f>& points) {
  for (Eigen::Vector3f& p : points) p = Eigen::Vector3f(p.x(), -p.y(), -p.z());
}

void FillCommonInfo(SequenceInfo& info, const fs::path& dir) {
  info.format = "nclt";
  info.path = dir.string();
  info.lidar_model = "hdl32";
}

class NcltSyncSource : public SkippableSource {
 public:
  explicit NcltSyncSource(const fs::path& dir) {
    FillCommonInfo(info_, dir);
    files_ = ListFiles(dir / "velodyne_sync", ".bin");
    for (const fs::path& f : files_) {
      const std::optional<std::int64_t> utime = NumericStem(f);
      const std::optional<TimeNs> stamp_ns = utime ? CheckedMicrosecondsToNs(*utime) : std::nullopt;
      if (!stamp_ns)
        throw InputError(
            fmt::format("{}: expected a name <utime>.bin (UNIX time in microseconds, at most {:.0f} s)",
                        f.string(), kMaxAbsStampSeconds));
      stamps_.push_back(*stamp_ns);
    }
    if (!std::is_sorted(stamps_.begin(), stamps_.end())) {
      throw InputError(fmt::format("{}: file names do not sort in time order (utimes of different lengths?)",
                                   (dir / "velodyne_sync").string()));
    }
    period_ns_ = MedianPeriod(stamps_).value_or(kHdl32PeriodNs);
    info_.num_frames = files_.size();
    streams_ = std::make_unique<NcltStreams>(dir, info_);
  }

  const SequenceInfo& Info() const override { return info_; }

  std::optional<Frame> Next() override {
    if (cursor_ >= files_.size()) return std::nullopt;
    Frame frame;
    frame.index = cursor_;
    frame.scan = ReadNcltSyncScan(files_[cursor_]);
    FlipToPgff(frame.scan.points_lidar);
    frame.scan.start_stamp_ns = stamps_[cursor_];
    frame.scan.duration_s = NsToSeconds(period_ns_);
    frame.imu = streams_->ImuUntil(frame.scan.EndStampNs());
    frame.T_world_body_gt = streams_->GroundTruthAt(frame.scan.EndStampNs());
    ++cursor_;
    return frame;
  }

  std::size_t Skip(std::size_t count) override {
    std::size_t skipped = 0;
    for (; skipped < count && cursor_ < files_.size(); ++skipped, ++cursor_) {
      streams_->ImuUntil(stamps_[cursor_] + period_ns_);
    }
    return skipped;
  }

 private:
  SequenceInfo info_;
  std::vector<fs::path> files_;
  std::vector<TimeNs> stamps_;
  TimeNs period_ns_ = kHdl32PeriodNs;
  std::unique_ptr<NcltStreams> streams_;
  std::size_t cursor_ = 0;
};

class NcltHitsSource : public SequenceSource {
 public:
  explicit NcltHitsSource(const fs::path& dir) : reader_(dir / "velodyne_hits.bin") {
    FillCommonInfo(info_, dir);
    info_.format = "nclt-hits";
    info_.has_point_time = true;
    info_.point_time_note =
        "per-packet utime of velodyne_hits.bin (us), relative to the sweep's first packet";
    streams_ = std::make_unique<NcltStreams>(dir, info_);
  }

  const SequenceInfo& Info() const override { return info_; }

  std::optional<Frame> Next() override {
    if (!pending_ && !ReadPacket()) return std::nullopt;
    Frame frame;
    frame.index = frames_++;
    const std::uint64_t start_us = pending_->utime_us;
    std::uint64_t last_us = start_us;
    double azimuth = Azimuth(*pending_, 0.0);
    while (pending_) {
      Append(*pending_, start_us, frame.scan);
      last_us = pending_->utime_us;
      pending_.reset();
      if (!ReadPacket()) break;
      const double next_azimuth = Azimuth(*pending_, azimuth);
      if (std::abs(next_azimuth - azimuth) > M_PI) break;  // wrapped around: the next sweep begins
      azimuth = next_azimuth;
    }
    FlipToPgff(frame.scan.points_lidar);
    const std::optional<TimeNs> start_ns = CheckedMicrosecondsToNs(static_cast<std::int64_t>(start_us));
    if (!start_ns) {
      throw InputError(fmt::format("{}: frame {}: packet utime {} us is beyond {:.0f} s", info_.path,
                                   frame.index, start_us, kMaxAbsStampSeconds));
    }
    frame.scan.start_stamp_ns = *start_ns;
    frame.scan.duration_s = static_cast<double>(last_us - start_us) * 1e-6;
    frame.imu = streams_->ImuUntil(frame.scan.EndStampNs());
    frame.T_world_body_gt = streams_->GroundTruthAt(frame.scan.EndStampNs());
    return frame;
  }

 private:
  bool ReadPacket() {
    NcltHitsPacket packet;
    if (!reader_.Next(packet)) return false;
    if (packet.utime_us < last_utime_us_) {
      throw InputError(fmt::format("{}: packet {}: utime {} us before the previous packet's {} us",
                                   info_.path + "/velodyne_hits.bin", packets_, packet.utime_us,
                                   last_utime_us_));
    }
    last_utime_us_ = packet.utime_us;
    ++packets_;
    pending_ = std::move(packet);
    return true;
  }

  // The azimuth of the packet's first hit away from the sensor, or `fallback` when it has none.
  static double Azimuth(const NcltHitsPacket& packet, double fallback) {
    for (const Eigen::Vector3f& p : packet.points) {
      if (p.head<2>().squaredNorm() > 0.01f)
        return std::atan2(static_cast<double>(p.y()), static_cast<double>(p.x()));
    }
    return fallback;
  }

  static void Append(const NcltHitsPacket& packet, std::uint64_t start_us, Scan& scan) {
    const float offset_s = static_cast<float>(static_cast<double>(packet.utime_us - start_us) * 1e-6);
    for (std::size_t i = 0; i < packet.points.size(); ++i) {
      scan.points_lidar.push_back(packet.points[i]);
      scan.intensity.push_back(packet.intensity[i]);
      scan.ring.push_back(packet.laser[i]);
      scan.time_offset_s.push_back(offset_s);
    }
  }

  SequenceInfo info_;
  NcltHitsReader reader_;
  std::optional<NcltHitsPacket> pending_;
  std::uint64_t last_utime_us_ = 0;
  std::size_t packets_ = 0, frames_ = 0;
  std::unique_ptr<NcltStreams> streams_;
};

}  // namespace

std::unique_ptr<SequenceSource> OpenNclt(const fs::path& dir, bool use_hits) {
  if (use_hits) {
    if (!fs::exists(dir / "velodyne_hits.bin")) {
      throw InputError(fmt::format("{}: missing (nclt-hits reads the packet stream)",
                                   (dir / "velodyne_hits.bin").string()));
    }
    return std::make_unique<NcltHitsSource>(dir);
  }
  if (!fs::is_directory(dir / "velodyne_sync")) {
    if (fs::exists(dir / "velodyne_hits.bin")) return std::make_unique<NcltHitsSource>(dir);
    throw InputError(
        fmt::format("{}: not an NCLT folder: expected velodyne_sync/ or velodyne_hits.bin", dir.string()));
  }
  return std::make_unique<NcltSyncSource>(dir);
}

}  // namespace pgff::loaders

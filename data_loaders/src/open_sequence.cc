// Format detection, dispatch to the readers and the --frames selection (open_sequence.h).
#include "pgff/loaders/open_sequence.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "common/file_list.h"
#include "bag/log_reader.h"
#include "common/source_base.h"
#include "logs/log_source.h"
#include "packets/pcap_sensor.h"
#include "pgff/common/error.h"
#include "pgff/loaders/kitti.h"
#include "pgff/loaders/kitti_raw.h"
#include "pgff/loaders/nclt.h"
#include "pgff/loaders/point_cloud_folder.h"
#include "pgff/loaders/sim_format.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLayouts =
    "manifest.json with \"format\": \"pgff-sim\" (sim); velodyne_points/ + oxts/ (kitti-raw); velodyne/ + "
    "times.txt or sequences/NN/velodyne/ (kitti); velodyne_sync/ or velodyne_hits.bin (nclt); *.ply files "
    "(ply-dir); *.pcd files (pcd-dir); *.bin files (bin-dir); a ROS 1 bag (rosbag1), a ROS 2 bag folder with "
    "metadata.yaml (ros2), an MCAP file (mcap), a Velodyne or Ouster pcap (velodyne-pcap, ouster-pcap)";

bool IsSimFolder(const fs::path& dir) {
  std::ifstream in(dir / "manifest.json");
  if (!in) return false;
  const nlohmann::json manifest = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return manifest.is_object() && manifest.value("format", "") == "pgff-sim";
}

bool HasKittiSequence(const fs::path& dir) {
  if (fs::is_directory(dir / "velodyne")) return true;
  std::error_code ec;
  for (fs::directory_iterator it(dir / "sequences", ec), end; !ec && it != end; it.increment(ec)) {
    if (fs::is_directory(it->path() / "velodyne")) return true;
  }
  return false;
}

// Applies a FrameRange to a source: passes over the frames before `first` (without decoding them when the
// source can) and ends after `end`.
class RangeSource : public SequenceSource {
 public:
  RangeSource(std::unique_ptr<SequenceSource> inner, const FrameRange& range)
      : inner_(std::move(inner)), range_(range), info_(inner_->Info()) {
    if (info_.num_frames) {
      const std::size_t n = *info_.num_frames;
      if (range_.first >= n || (range_.end && *range_.end > n)) {
        throw InputError(fmt::format("--frames {}: out of range, {} has {} frames (0:{})", range_.ToString(),
                                     info_.path, n, n));
      }
      info_.num_frames = range_.end.value_or(n) - range_.first;
    }
  }

  const SequenceInfo& Info() const override {
    info_.warnings = inner_->Info().warnings;  // loaders add warnings while streaming
    return info_;
  }

  std::optional<Frame> Next() override {
    if (!started_) SkipToFirst();
    if (range_.end && delivered_ >= *range_.end - range_.first) return std::nullopt;
    std::optional<Frame> frame = inner_->Next();
    if (frame) ++delivered_;
    return frame;
  }

 private:
  void SkipToFirst() {
    started_ = true;
    std::size_t skipped = 0;
    if (auto* skippable = dynamic_cast<SkippableSource*>(inner_.get())) {
      skipped = skippable->Skip(range_.first);
    } else {
      while (skipped < range_.first && inner_->Next()) ++skipped;
    }
    if (skipped < range_.first) {
      throw InputError(fmt::format("--frames {}: out of range, {} ended after {} frames", range_.ToString(),
                                   info_.path, skipped));
    }
  }

  std::unique_ptr<SequenceSource> inner_;
  FrameRange range_;
  mutable SequenceInfo info_;
  bool started_ = false;
  std::size_t delivered_ = 0;
};

std::unique_ptr<SequenceSource> OpenFormat(const fs::path& path, const std::string& format,
                                           const LoaderOptions& options) {
  if (format == "sim") return OpenSimSequence(path);
  if (format == "kitti") return OpenKittiOdometry(path, options);
  if (format == "kitti-raw") return OpenKittiRaw(path, options);
  if (format == "nclt" || format == "nclt-hits") return OpenNclt(path, format == "nclt-hits");
  if (format == "ply-dir" || format == "pcd-dir" || format == "bin-dir")
    return OpenPointCloudFolder(path, format, options);
  if (format == "rosbag1" || format == "ros2" || format == "mcap") return OpenLogSequence(path, format, options);
  if (format == "velodyne-pcap") return OpenVelodynePcapSequence(path, options);
  if (format == "ouster-pcap") return OpenOusterPcapSequence(path, options);
  throw InputError(
      fmt::format("--format '{}': unknown; expected one of {}", format, fmt::join(SequenceFormats(), ", ")));
}

// Users often pass the scan folder itself (NCLT's velodyne_sync/, KITTI's velodyne/): its .bin files would
// otherwise be taken for a bin-dir of another record layout. The sequence is the folder above.
fs::path SequenceFolder(const fs::path& path) {
  const fs::path normal = fs::absolute(path).lexically_normal();
  const fs::path dir = normal.filename().empty() ? normal.parent_path() : normal;
  const std::string name = dir.filename().string();
  if (name == "velodyne_sync") return dir.parent_path();
  if (name == "velodyne" && fs::exists(dir.parent_path() / "times.txt")) return dir.parent_path();
  return path;
}

}  // namespace

const std::vector<std::string>& SequenceFormats() {
  static const std::vector<std::string> formats = {"auto",      "sim",     "kitti",   "kitti-raw", "nclt",
                                                   "nclt-hits", "ply-dir", "pcd-dir", "bin-dir",
                                                   "rosbag1",   "ros2",    "mcap",    "velodyne-pcap", "ouster-pcap"};
  return formats;
}

std::string DetectFormat(const fs::path& path) {
  if (!fs::exists(path)) throw InputError(fmt::format("{}: does not exist", path.string()));
  const std::string log_format = DetectLogFormat(path);
  if (log_format == "ros1") return "rosbag1";
  if (log_format == "ros2-sqlite") return "ros2";
  if (log_format == "mcap") return fs::is_directory(path) ? "ros2" : "mcap";
  if (!fs::is_directory(path)) {
    if (IsPcapFile(path)) return DetectPcapSensor(path);
    throw InputError(fmt::format("{}: expected a sequence folder or a log file; looked for: {}", path.string(), kLayouts));
  }
  if (IsSimFolder(path)) return "sim";
  if (fs::is_directory(path / "velodyne_points") && fs::is_directory(path / "oxts")) return "kitti-raw";
  if (HasKittiSequence(path)) return "kitti";
  if (fs::is_directory(path / "velodyne_sync") || fs::exists(path / "velodyne_hits.bin")) return "nclt";
  if (!ListFiles(path, ".ply").empty()) return "ply-dir";
  if (!ListFiles(path, ".pcd").empty()) return "pcd-dir";
  if (!ListFiles(path, ".bin").empty()) return "bin-dir";
  throw InputError(fmt::format("{}: no known layout; looked for: {}", path.string(), kLayouts));
}

std::unique_ptr<SequenceSource> OpenSequence(const fs::path& path, const std::string& format,
                                             const FrameRange& range, const LoaderOptions& options) {
  const fs::path folder =
      format == "auto" || format == "kitti" || format == "nclt" ? SequenceFolder(path) : path;
  const std::string resolved = format == "auto" ? DetectFormat(folder) : format;
  std::unique_ptr<SequenceSource> source = OpenFormat(folder, resolved, options);
  if (range.All()) return source;
  return std::make_unique<RangeSource>(std::move(source), range);
}

}  // namespace pgff::loaders

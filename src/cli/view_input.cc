#include "view_input.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "pgff/common/error.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"

namespace pgff::cli {

namespace fs = std::filesystem;

namespace {

// Frames a quick look reads when no --frames range is given: a few seconds of a 10 Hz LiDAR.
constexpr std::size_t kQuickLookFrames = 20;

// "[0.112, 0.176, -0.247]" of config_resolved.yaml; nullopt when it is not three numbers.
std::optional<Eigen::Vector3d> ParseVector3(const std::string& text) {
  std::string cleaned = text;
  for (char& c : cleaned)
    if (c == '[' || c == ']' || c == ',') c = ' ';
  std::istringstream in(cleaned);
  Eigen::Vector3d v;
  if (!(in >> v.x() >> v.y() >> v.z())) return std::nullopt;
  return v;
}

// T_imu_lidar the run used when the source did not give one (pipeline/run_plan.cc: config extrinsic,
// identity for LiDAR-only); R = Rz(yaw) Ry(pitch) Rx(roll) (common/sensor_params.h).
Eigen::Isometry3d RunExtrinsic(const results::ResultsFolder& folder) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (folder.run.value("mode", std::string()) == "lidar-only") return T;
  const auto sensor = folder.config.find("sensor");
  if (sensor == folder.config.end()) return T;
  const auto t = sensor->second.find("t_imu_lidar_m"), rpy = sensor->second.find("rpy_imu_lidar_deg");
  if (t == sensor->second.end() || rpy == sensor->second.end()) return T;
  const auto t_m = ParseVector3(t->second), rpy_deg = ParseVector3(rpy->second);
  if (!t_m || !rpy_deg) return T;
  const Eigen::Vector3d rad = *rpy_deg * M_PI / 180.0;
  T.linear() = (Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = *t_m;
  return T;
}

}  // namespace

bool IsResultsOrPly(const fs::path& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return path.extension() == ".ply";
  if (!fs::is_directory(path, ec)) return false;
  // Not frames.csv alone: the simulator's sequence folder has one too.
  for (const char* name :
       {results::kRunJson, results::kTrajectoryTum, results::kOdometryTum, results::kMapPly})
    if (fs::exists(path / name, ec)) return true;
  return false;
}

AttributedCloud ScanCloud(const Scan& scan) {
  AttributedCloud cloud;
  cloud.points = scan.points_lidar;
  if (scan.HasTime()) cloud.attributes.push_back({"time", scan.time_offset_s});
  if (scan.HasIntensity()) cloud.attributes.push_back({"intensity", scan.intensity});
  if (scan.HasRing()) {
    PointAttribute ring{"ring", std::vector<float>(scan.ring.begin(), scan.ring.end())};
    cloud.attributes.push_back(std::move(ring));
  }
  return cloud;
}

std::map<long, AttributedCloud> ReadSequenceScans(const fs::path& path, const loaders::FrameRange& range,
                                                  const loaders::LoaderOptions& options) {
  // Without a range: the first frames of the stream (a shorter sequence is not out of range).
  const auto source = loaders::OpenSequence(path, "auto", range, options);
  std::map<long, AttributedCloud> scans;
  while (!range.All() || scans.size() < kQuickLookFrames) {
    auto frame = source->Next();
    if (!frame) break;
    scans[static_cast<long>(frame->index)] = ScanCloud(frame->scan);
  }
  if (scans.empty()) throw InputError(fmt::format("{}: no frame in {}", path.string(), range.ToString()));
  return scans;
}

viewer::InputScanReader FolderInputReader(const fs::path& dir, std::string& note) {
  const results::ResultsFolder folder = results::LoadResultsFolder(dir);
  const nlohmann::json& input = folder.run.contains("input") ? folder.run["input"] : nlohmann::json();
  const std::string path_text = input.is_object() ? input.value("path", std::string()) : std::string();
  const std::string format = input.is_object() ? input.value("format", std::string("auto")) : "auto";
  std::error_code ec;
  fs::path input_path = path_text;
  if (!path_text.empty() && input_path.is_relative()) input_path = dir / input_path;
  if (path_text.empty() || !fs::exists(input_path, ec)) {
    note = path_text.empty() ? "run.json names no input"
                             : fmt::format("the input {} is not available", input_path.string());
    return {};
  }
  note = fmt::format("input {} ({})", input_path.string(), format);
  const Eigen::Isometry3f T_body_lidar_config = RunExtrinsic(folder).cast<float>();
  return [input_path, format, T_body_lidar_config](long frame) -> AttributedCloud {
    if (frame < 0) return {};
    try {
      const loaders::FrameRange one{static_cast<std::size_t>(frame), static_cast<std::size_t>(frame) + 1};
      const auto source = loaders::OpenSequence(input_path, format, one);
      const auto f = source->Next();
      if (!f) return {};
      const loaders::SequenceInfo& info = source->Info();
      const Eigen::Isometry3f T = info.extrinsic_known ? info.T_imu_lidar.cast<float>() : T_body_lidar_config;
      AttributedCloud cloud = ScanCloud(f->scan);
      for (Eigen::Vector3f& p : cloud.points) p = T * p;
      return cloud;
    } catch (const InputError& e) {
      // A broken input must not close the window: the frame shows no scan and the terminal says why.
      std::cerr << "pgff view: frame " << frame << ": " << e.what() << "\n";
      return {};
    }
  };
}

}  // namespace pgff::cli

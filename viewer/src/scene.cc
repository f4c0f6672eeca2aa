#include "pgff/viewer/scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <utility>

#include "pgff/common/error.h"
#include "pgff/eval/align.h"
#include "pgff/eval/association.h"
#include "pgff/results/ply.h"
#include "pgff/viewer/display_cloud.h"

namespace pgff::viewer {

namespace fs = std::filesystem;

namespace {

// Frame stamps and pose stamps are both scan-end stamps; 50 ms is the tolerance FramePosition uses.
constexpr TimeNs kStampToleranceNs = 50'000'000;

std::vector<std::pair<TimeNs, long>> SortedFrameStamps(const results::FramesTable& frames) {
  std::vector<std::pair<TimeNs, long>> stamps;
  const std::vector<double> index = frames.Column("index"), stamp = frames.Column("stamp_ns");
  for (std::size_t r = 0; r < frames.rows && r < index.size() && r < stamp.size(); ++r) {
    if (std::isfinite(index[r]) && std::isfinite(stamp[r]))
      stamps.emplace_back(static_cast<TimeNs>(stamp[r]), static_cast<long>(index[r]));
  }
  std::sort(stamps.begin(), stamps.end());
  return stamps;
}

long NearestFrame(const std::vector<std::pair<TimeNs, long>>& stamps, TimeNs t) {
  auto it = std::lower_bound(stamps.begin(), stamps.end(), std::make_pair(t, long{-1}));
  long best = -1;
  TimeNs best_dt = kStampToleranceNs + 1;
  for (auto c : {it, it == stamps.begin() ? it : std::prev(it)}) {
    if (c == stamps.end()) continue;
    const TimeNs dt = std::llabs(c->first - t);
    if (dt < best_dt) best_dt = dt, best = c->second;
  }
  return best;
}

void LoadLoops(const results::ResultsFolder& folder, ViewerScene& scene) {
  if (!folder.loops) return;
  std::set<long> keyframes;
  for (const results::LoopRecord& r : *folder.loops) {
    keyframes.insert(r.query_frame);
    keyframes.insert(r.match_frame);
    const auto q = scene.PoseOfFrame(r.query_frame), m = scene.PoseOfFrame(r.match_frame);
    if (!q || !m) continue;
    scene.loops.push_back(
        {r.query_frame, r.match_frame, r.status, scene.estimated.Position(*q), scene.estimated.Position(*m)});
  }
  scene.keyframes.assign(keyframes.begin(), keyframes.end());
}

// The map is in the estimate's world frame; the simulator's ground truth is in its own, so it is moved onto
// the estimate (SE(3) Umeyama on stamp-associated poses, the alignment of the figures and of evo).
Trajectory GroundTruthInEstimateFrame(const Trajectory& ground_truth, const Trajectory& estimate) {
  if (ground_truth.Size() < 3 || estimate.Size() < 3) return ground_truth;
  const eval::Association association = eval::Associate(ground_truth, estimate);
  if (!association.Ok() || association.Size() < 3) return ground_truth;
  const Trajectory gt = eval::Subset(ground_truth, association.ref_indices);
  const Trajectory est = eval::Subset(estimate, association.est_indices);
  const auto transform = eval::ComputeAlignment(est, gt, eval::Alignment::kSe3);
  return transform ? eval::Transformed(ground_truth, *transform) : ground_truth;
}

void LoadFolder(const fs::path& dir, const SceneOptions& options, ViewerScene& scene) {
  results::ResultsFolder folder = results::LoadResultsFolder(dir, options.ground_truth);
  if (!folder.map_ply.empty()) scene.map = results::ReadPly(folder.map_ply);
  scene.estimated = std::move(folder.trajectory);
  scene.odometry = std::move(folder.odometry);
  if (folder.ground_truth)
    scene.ground_truth = GroundTruthInEstimateFrame(*folder.ground_truth, scene.estimated);
  scene.frames = std::move(folder.frames);
  scene.warnings = std::move(folder.warnings);
  scene.pose_frames = FramesOfPoses(scene.estimated, scene.frames);
  scene.odometry_frames = FramesOfPoses(scene.odometry, scene.frames);
  for (const fs::path& snapshot : folder.snapshots)
    if (const auto frame = SnapshotFrame(snapshot)) scene.snapshots[*frame] = snapshot;
  LoadLoops(folder, scene);
}

}  // namespace

std::vector<long> ViewerScene::FrameIndices() const {
  std::vector<long> indices;
  for (const auto& entry : sequence_scans) indices.push_back(entry.first);
  if (!frames) return indices;
  for (double v : frames->Column("index"))
    if (std::isfinite(v)) indices.push_back(static_cast<long>(v));
  return indices;
}

std::optional<std::size_t> ViewerScene::PoseOfFrame(long frame) const {
  const auto it = std::find(pose_frames.begin(), pose_frames.end(), frame);
  if (frame < 0 || it == pose_frames.end()) return std::nullopt;
  return static_cast<std::size_t>(it - pose_frames.begin());
}

Eigen::Isometry3d ViewerScene::ScanCorrection(long frame) const {
  const auto est = PoseOfFrame(frame);
  const auto odo = std::find(odometry_frames.begin(), odometry_frames.end(), frame);
  if (!est || frame < 0 || odo == odometry_frames.end()) return Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d& T_world_odometry =
      odometry.poses[static_cast<std::size_t>(odo - odometry_frames.begin())];
  return estimated.poses[*est] * T_world_odometry.inverse();
}

std::string ViewerScene::ScanSource(long frame) const {
  if (snapshots.count(frame) > 0) return "snapshot";
  if (sequence_scans.count(frame) > 0) return "sequence";
  if (input_scans && PoseOfFrame(frame)) return "input";
  return "";
}

AttributedCloud ViewerScene::FrameScan(long frame) const {
  if (const auto it = sequence_scans.find(frame); it != sequence_scans.end()) return it->second;
  const std::string from = ScanSource(frame);
  if (from.empty()) return {};
  if (frame == cached_frame_) return cached_scan_;
  // Snapshots are in the odometry's world frame; input scans in the body frame at the frame's pose.
  const bool snapshot = from == "snapshot";
  AttributedCloud scan = snapshot ? results::ReadPly(snapshots.at(frame)) : input_scans(frame);
  const Eigen::Isometry3f T =
      (snapshot ? ScanCorrection(frame) : estimated.poses[*PoseOfFrame(frame)]).cast<float>();
  for (Eigen::Vector3f& p : scan.points) p = T * p;
  cached_frame_ = frame;
  cached_scan_ = scan;
  return scan;
}

ViewerScene SequenceScene(const fs::path& source, std::map<long, AttributedCloud> scans) {
  ViewerScene scene;
  scene.source = source;
  scene.sequence_scans = std::move(scans);
  scene.input_note =
      fmt::format("{} frames of {} in the sensor frame", scene.sequence_scans.size(), source.string());
  return scene;
}

std::vector<long> FramesOfPoses(const Trajectory& poses, const std::optional<results::FramesTable>& frames) {
  std::vector<long> result(poses.Size(), -1);
  if (!frames) return result;
  const auto stamps = SortedFrameStamps(*frames);
  if (poses.HasStamps() && !stamps.empty()) {
    for (std::size_t i = 0; i < poses.Size(); ++i) result[i] = NearestFrame(stamps, poses.stamps_ns[i]);
    return result;
  }
  const std::vector<double> index = frames->Column("index");
  if (index.size() == poses.Size()) {
    for (std::size_t i = 0; i < poses.Size(); ++i)
      result[i] = std::isfinite(index[i]) ? static_cast<long>(index[i]) : -1;
  }
  return result;
}

std::optional<long> SnapshotFrame(const fs::path& file) {
  const std::string name = file.filename().string();
  const std::string prefix = "frame_", suffix = ".ply";
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return std::nullopt;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 12 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return std::stol(digits);
}

ViewerScene LoadScene(const fs::path& path, const SceneOptions& options) {
  ViewerScene scene;
  scene.source = path;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    LoadFolder(path, options, scene);
  } else if (fs::is_regular_file(path, ec) && path.extension() == ".ply") {
    scene.map = results::ReadPly(path);
  } else {
    throw InputError(fmt::format("{}: expected a results folder of pgff run or a .ply file", path.string()));
  }
  SetFullResolution(scene, false, options.point_budget);
  return scene;
}

void SetFullResolution(ViewerScene& scene, bool full, std::size_t point_budget) {
  BudgetSubsample display = SubsampleToBudget(scene.map, full ? scene.map.Size() : point_budget);
  scene.map_display = std::move(display.cloud);
  scene.display_voxel_m = display.voxel_m;
}

}  // namespace pgff::viewer

#include "pgff/results/results_writer.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/results/atomic_file.h"
#include "pgff/results/layout.h"
#include "pgff/results/ply.h"

namespace pgff::results {

namespace fs = std::filesystem;

const char* FramesCsvHeader() {
  return "index,stamp_ns,points_in,points_used,correspondences,iterations,converged,condition_number,"
         "degenerate,deskewed,n_eff,max_particle_weight,resampled,num_particles,share_evaluated,mean_"
         "surprise,"
         "mean_consensus,mean_weight,prior_sigma_pos_m,prior_sigma_rot_deg,sigma_pos_m,sigma_rot_deg,ms_imu,"
         "ms_preprocess,ms_weights,ms_update,ms_map,ms_total,note";
}

namespace {

std::string Number(double v) {
  return std::isnan(v) ? std::string() : fmt::format("{:.6g}", v);
}

std::ofstream OpenText(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw RuntimeError(fmt::format("{}: cannot open for writing", path.string()));
  return out;
}

}  // namespace

ResultsWriter::ResultsWriter(const fs::path& dir, const std::string& config_resolved_yaml) : dir_(dir) {
  fs::create_directories(dir_);
  WriteFileAtomic(dir_ / kConfigResolved, config_resolved_yaml);
  frames_csv_ = OpenText(dir_ / kFramesCsv);  // streamed, not atomic: an interrupted run keeps its rows
  frames_csv_ << FramesCsvHeader() << '\n';
  frames_csv_.flush();
  if (!frames_csv_) throw RuntimeError(fmt::format("{}: write failed", (dir_ / kFramesCsv).string()));
}

void ResultsWriter::WriteFrame(const FrameDiagnostics& f) {
  frame_stamps_ns_.push_back(f.stamp_ns);
  frames_csv_ << fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{"
      ":.3f},{}\n",
      f.index, f.stamp_ns, f.points_in, f.points_used, f.correspondences, f.iterations, f.converged ? 1 : 0,
      Number(f.condition_number), f.degenerate ? 1 : 0, f.deskewed ? 1 : 0, Number(f.weighting.n_eff),
      Number(f.weighting.max_particle_weight), f.weighting.resampled ? 1 : 0, f.weighting.num_particles,
      Number(f.weighting.share_evaluated), Number(f.weighting.mean_surprise),
      Number(f.weighting.mean_consensus), Number(f.weighting.mean_weight), Number(f.prior_sigma_pos_m),
      Number(f.prior_sigma_rot_deg), Number(f.sigma_pos_m), Number(f.sigma_rot_deg), f.ms.imu,
      f.ms.preprocess, f.ms.weights, f.ms.update, f.ms.map, f.ms.total, f.note);
  frames_csv_.flush();
  if (!frames_csv_) {
    throw RuntimeError(fmt::format("{}: write failed at frame {} ({}; disk full?)",
                                   (dir_ / kFramesCsv).string(), f.index, std::strerror(errno)));
  }
}

void ResultsWriter::WriteTrajectories(const Trajectory& final_poses, const Trajectory& odometry_poses) {
  CommitAtomically(dir_ / kTrajectoryTum, [&](const fs::path& tmp) { pgff::WriteTum(tmp, final_poses); });
  const Trajectory kitti_rows = KittiRowsPerFrame(final_poses, frame_stamps_ns_);
  CommitAtomically(dir_ / kTrajectoryKitti, [&](const fs::path& tmp) { pgff::WriteKitti(tmp, kitti_rows); });
  CommitAtomically(dir_ / kOdometryTum, [&](const fs::path& tmp) { pgff::WriteTum(tmp, odometry_poses); });
}

void ResultsWriter::WriteLoopsCsv(const LoopCloser* closer) {
  results::WriteLoopsCsv(dir_ / kLoopsCsv, closer);
}

void ResultsWriter::WriteLoopEdgesCsv(const std::vector<LoopEdgeRecord>& edges) {
  results::WriteLoopEdgesCsv(dir_ / kLoopEdgesCsv, edges);
}

void ResultsWriter::WriteOdometryCovariances(const StampedPoseCovariances& covariances) {
  WritePoseCovariancesCsv(dir_ / kOdometryCovarianceCsv, covariances);
}

void ResultsWriter::WriteMap(const AttributedCloud& map) {
  WritePly(dir_ / kMapPly, map);
}

void ResultsWriter::WriteSnapshot(std::size_t frame_index, const AttributedCloud& cloud) {
  fs::create_directories(dir_ / kSnapshotsDir);
  WritePly(dir_ / kSnapshotsDir / SnapshotFileName(frame_index), cloud);
}

// Strings from the input (file names, --out, messages quoting a file) may hold bytes that are not UTF-8:
// they are replaced by U+FFFD rather than failing the write and losing run.json.
void ResultsWriter::WriteRunJson(const nlohmann::json& manifest) {
  nlohmann::json run = manifest;
  run[kFormatVersionKey] = kFormatVersion;
  WriteFileAtomic(dir_ / kRunJson, run.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + '\n');
}

Trajectory KittiRowsPerFrame(const Trajectory& poses, const std::vector<TimeNs>& frame_stamps_ns) {
  Trajectory rows;
  if (poses.Empty()) return rows;
  std::size_t next = 0;  // the first pose with a stamp after the current frame's
  for (const TimeNs stamp : frame_stamps_ns) {
    while (next < poses.Size() && poses.stamps_ns[next] <= stamp) ++next;
    rows.Add(stamp, poses.poses[next == 0 ? 0 : next - 1]);
  }
  return rows;
}

void WriteEvalJson(const fs::path& dir, const nlohmann::json& eval) {
  WriteFileAtomic(dir / kEvalJson, eval.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace pgff::results

#include "pgff/app/folder_sink.h"

#include <fmt/format.h>

#include <fstream>
#include <string>

#include "pgff/common/error.h"
#include "pgff/eval/pose_covariance_io.h"
#include "pgff/mapping/ply_io.h"

namespace pgff {

namespace fs = std::filesystem;

namespace {

// Binary mode: the text goes to the file byte for byte.
void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary);
  if (!file) throw RuntimeError(fmt::format("{}: cannot open for writing", path.string()));
  file << text;
  if (!file) throw RuntimeError(fmt::format("{}: write failed", path.string()));
}

}  // namespace

FolderSink::FolderSink(fs::path dir) : dir_(std::move(dir)) {}

ResultsWriter& FolderSink::writer() {
  PGFF_CHECK(writer_ != nullptr, "FolderSink {}: BeginRun was not called", dir_.string());
  return *writer_;
}

void FolderSink::BeginRun(const PgffConfig& config) {
  writer_ = std::make_unique<ResultsWriter>(dir_, config);
}

void FolderSink::OnFrame(const FrameDiagnostics& frame) {
  writer().WriteFrame(frame);
}

void FolderSink::OnSnapshot(std::size_t frame_index, const AttributedCloud& cloud) {
  const fs::path snapshots = dir_ / "snapshots";
  fs::create_directories(snapshots);
  WritePly((snapshots / fmt::format("frame_{:06d}.ply", frame_index)).string(), cloud);
}

void FolderSink::EndRun(const pipeline::RunOutputs& outputs) {
  writer().WriteTrajectories(outputs.corrected, outputs.odometry);
  WriteText(dir_ / "loops.csv", outputs.loops_csv);
  WriteText(dir_ / "loop_edges.csv", LoopEdgesCsv(outputs.loop_events));
  WritePly((dir_ / "map.ply").string(), outputs.map);
  eval::WritePoseCovariancesCsv(dir_ / "odometry_covariance.csv",
                                {outputs.odometry.stamps_ns, outputs.odometry_covariances});
  writer().WriteRunJson(outputs.manifest);
}

}  // namespace pgff

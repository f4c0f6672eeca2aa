#include "pgff/app/folder_sink.h"

#include <string>
#include <vector>

#include "pgff/app/config_loader.h"
#include "pgff/common/error.h"

namespace pgff {

namespace fs = std::filesystem;

namespace {

std::vector<results::LoopEdgeRecord> LoopEdges(const std::vector<LoopEvent>& events) {
  std::vector<results::LoopEdgeRecord> edges;
  edges.reserve(events.size());
  for (const LoopEvent& e : events) {
    edges.push_back({e.hypothesis_id, e.query_keyframe, e.match_keyframe, e.query_frame, e.match_frame,
                     e.commit_frame, e.T_match_query});
  }
  return edges;
}

}  // namespace

FolderSink::FolderSink(fs::path dir) : dir_(std::move(dir)) {}

results::ResultsWriter& FolderSink::writer() {
  PGFF_CHECK(writer_ != nullptr, "FolderSink {}: BeginRun was not called", dir_.string());
  return *writer_;
}

void FolderSink::BeginRun(const PgffConfig& config) {
  writer_ = std::make_unique<results::ResultsWriter>(dir_, DumpConfigYaml(config));
}

void FolderSink::OnFrame(const FrameDiagnostics& frame) { writer().WriteFrame(frame); }

void FolderSink::OnSnapshot(std::size_t frame_index, const AttributedCloud& cloud) {
  writer().WriteSnapshot(frame_index, cloud);
}

// run.json last: a folder whose run.json exists is complete (or says in "stopped" why it is not).
void FolderSink::EndRun(const pipeline::RunOutputs& outputs) {
  writer().WriteTrajectories(outputs.corrected, outputs.odometry);
  writer().WriteLoopsCsv(outputs.loop_audit);
  writer().WriteLoopEdgesCsv(LoopEdges(outputs.loop_events));
  writer().WriteMap(outputs.map);
  writer().WriteOdometryCovariances({outputs.odometry.stamps_ns, outputs.odometry_covariances});
  writer().WriteRunJson(outputs.manifest);
}

}  // namespace pgff

// The results folder of `pgff run` (DESIGN.md section 5) as a pipeline::ResultsSink, on top of
// ResultsWriter and the PLY/CSV writers: frames.csv streamed per frame, snapshots/frame_NNNNNN.ply as
// they come, the trajectories, loops.csv, loop_edges.csv, map.ply, odometry_covariance.csv and run.json
// (last) at the end of the run.
#pragma once

#include <filesystem>
#include <memory>

#include "pgff/pipeline/results_sink.h"
#include "pgff/results/results_writer.h"

namespace pgff {

class FolderSink : public pipeline::ResultsSink {
 public:
  /// Nothing is written before BeginRun (which creates the folder).
  explicit FolderSink(std::filesystem::path dir);

  void BeginRun(const PgffConfig& config) override;
  void OnFrame(const FrameDiagnostics& frame) override;
  void OnSnapshot(std::size_t frame_index, const AttributedCloud& cloud) override;
  void EndRun(const pipeline::RunOutputs& outputs) override;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  results::ResultsWriter& writer();

  std::filesystem::path dir_;
  std::unique_ptr<results::ResultsWriter> writer_;
};

}  // namespace pgff

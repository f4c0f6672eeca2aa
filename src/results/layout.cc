#include "pgff/results/layout.h"

#include <fmt/format.h>

namespace pgff::results {

std::string SnapshotFileName(std::size_t index) {
  return fmt::format("frame_{:06d}.ply", index);
}

std::vector<std::string> RunOutputNames() {
  return {kRunJson,        kEvalJson,     kFramesCsv,    kTrajectoryTum,         kTrajectoryKitti,
          kOdometryTum,    kLoopsCsv,     kLoopEdgesCsv, kOdometryCovarianceCsv, kMapPly,
          kConfigResolved, kSnapshotsDir, kReportDir};
}

bool IsTemporaryOutputName(const std::string& file_name) {
  return file_name.find(".tmp-") != std::string::npos;
}

}  // namespace pgff::results

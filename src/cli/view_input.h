// The inputs `pgff view` reads through the loaders (the viewer module does not depend on them): a sequence
// or log for a quick look, and a results folder's input for frames without a snapshot.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "pgff/common/scan.h"
#include "pgff/loaders/open_sequence.h"
#include "pgff/mapping/attributed_cloud.h"
#include "pgff/viewer/scene.h"

namespace pgff::cli {

/// True for what `pgff view` opens as results: a .ply file, or a folder with run.json, trajectory_tum.txt,
/// odometry_tum.txt or map.ply. Anything else is opened as a sequence (loaders::OpenSequence).
bool IsResultsOrPly(const std::filesystem::path& path);

/// A scan as a cloud in its own (sensor) frame with the attributes it has: time (s from the sweep start),
/// intensity, ring.
AttributedCloud ScanCloud(const Scan& scan);

/// The frames of `range` (default the first 20: a quick look, not the whole log) in the sensor frame.
/// Throws InputError from the loaders (naming the file and what was expected).
std::map<long, AttributedCloud> ReadSequenceScans(const std::filesystem::path& path,
                                                  const loaders::FrameRange& range,
                                                  const loaders::LoaderOptions& options);

/// The input named in the folder's run.json (input.path, input.format) as a reader of one frame's scan in
/// the run's body frame (T_imu_lidar of the source when it knows it, else config_resolved.yaml's sensor
/// extrinsic; identity for a LiDAR-only run). Without a readable input the reader is empty and `note` says
/// why; otherwise `note` names the input.
viewer::InputScanReader FolderInputReader(const std::filesystem::path& dir, std::string& note);

}  // namespace pgff::cli

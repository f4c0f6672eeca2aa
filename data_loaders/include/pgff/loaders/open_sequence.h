// Opening any supported input as a SequenceSource: format detection by folder layout, the `--frames A:B`
// selection and the options that change what a loader delivers.
//
// Formats (the layout each one is recognised by):
//   sim        manifest.json with "format": "pgff-sim"                          (sim_format.h)
//   kitti      velodyne/*.bin + times.txt, or sequences/NN/ holding them          (kitti.h)
//   kitti-raw  velodyne_points/ + oxts/ (a <drive>_sync folder)                  (kitti_raw.h)
//   nclt       velodyne_sync/ or velodyne_hits.bin (+ ms25.csv, groundtruth*.csv) (nclt.h)
//   nclt-hits  as nclt, but the sweeps are cut from velodyne_hits.bin (per-packet time)
//   ply-dir    a folder of .ply files                                             (point_cloud_folder.h)
//   pcd-dir    a folder of .pcd files
//   bin-dir    a folder of KITTI-style .bin files without the KITTI layout
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

/// Frames [first, end) of a source, positions as the source counts them (Frame::index).
struct FrameRange {
  std::size_t first = 0;
  std::optional<std::size_t> end;  ///< exclusive; nullopt = to the last frame

  /// Parses "A:B", "A:", ":B", ":" or "" (all frames). Throws InputError naming the text when it is not
  /// of that form or when B <= A.
  static FrameRange Parse(std::string_view text);
  bool All() const { return first == 0 && !end; }
  std::string ToString() const;
};

struct LoaderOptions {
  /// KITTI odometry / KITTI raw / bin-dir: synthesize per-point time from the azimuth (kitti.h,
  /// AzimuthTimeOffsets). Off by default: the data has none and a synthesized time is a model.
  bool synthesize_point_time = false;
  /// KITTI raw: which OXTS fields become the IMU sample: "xyz" (ax ay az / wx wy wz, the vehicle-body axes
  /// of the OXTS unit, i.e. the frame whose pose the GT is) or "flu" (af al au / wf wl wu, axes kept
  /// parallel to the earth surface). See kitti_raw.h.
  std::string kitti_raw_imu_axes = "xyz";
  /// PLY / PCD folders: unit of the per-point time field, "auto" (detected, point_cloud_folder.h) or
  /// "s", "ms", "us", "ns".
  std::string point_time_unit = "auto";
};

/// The format names OpenSequence accepts ("auto" first).
const std::vector<std::string>& SequenceFormats();

/// The format of `path` by its layout. Throws InputError listing every layout that was looked for when
/// none matches.
std::string DetectFormat(const std::filesystem::path& path);

/// Opens `path` as `format` ("auto" = DetectFormat) restricted to `range`. A path ending in velodyne_sync/,
/// or in velodyne/ beside a times.txt (formats auto, nclt, kitti), opens the sequence folder above it. Throws InputError for an
/// unknown format, a layout that does not match the format, or a range outside the sequence (when its
/// length is known here; otherwise Next() throws when the stream ends before range.first).
std::unique_ptr<SequenceSource> OpenSequence(const std::filesystem::path& path,
                                             const std::string& format = "auto", const FrameRange& range = {},
                                             const LoaderOptions& options = {});

}  // namespace pgff::loaders

// A small synthetic results folder with every file the figures read, written by the tests.
#pragma once

#include <filesystem>

namespace pgff::render::testing {

struct SyntheticOptions {
  int frames = 200;
  bool map = true;
  bool snapshots = true;
  bool loops = true;
  bool ground_truth = true;
  double drift = 0.02;  ///< lateral drift of the estimate per frame, metres (for a second run)
  int map_points = 20000;
  int snapshot_points = 6000;
};

/// Writes trajectory_tum.txt, odometry_tum.txt, ground_truth_tum.txt, frames.csv, loops.csv, map.ply,
/// snapshots/frame_000100.ply, run.json and config_resolved.yaml into `dir` (created).
void WriteSyntheticResults(const std::filesystem::path& dir, const SyntheticOptions& options = {});

/// A fresh folder under the system temp dir, unique per process and name.
std::filesystem::path FreshDir(const std::string& name);

}  // namespace pgff::render::testing

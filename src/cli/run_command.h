// `pgff run` as a function, so that `pgff demo` runs exactly what a user's `pgff run` would.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"

namespace pgff::cli {

struct RunOptions {
  std::string input;
  std::string format = "auto";
  std::string config_file;
  std::string preset;
  std::string method;
  std::string loop;
  std::string mode;
  std::string frames;
  std::string point_time_unit = "auto";  ///< LoaderOptions: PLY/PCD time field unit
  std::string kitti_raw_imu = "xyz";     ///< LoaderOptions: KITTI raw OXTS axes
  std::string out = "pgff_results";
  int seed = -1;
  int threads = 0;
};

/// Runs the pipeline and writes the results folder; returns the run.json manifest.
nlohmann::json RunCommand(const RunOptions& options, Context& ctx);

}  // namespace pgff::cli

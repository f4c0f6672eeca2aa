// `pgff eval run` as a function (cmd_eval_run.cc), so that `pgff bench` and `pgff demo` evaluate a results
// folder exactly as a user's `pgff eval run DIR` does.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace pgff::cli {

struct EvalRunArgs {
  std::string dir;       ///< results folder of `pgff run`
  std::string gt;        ///< TUM or KITTI poses file, or a simulator folder; empty: the run's input
  std::string loops_gt;  ///< true revisits (loops_gt.csv layout); empty: the ground truth's or computed
  double loop_radius_m = 5.0;
  double loop_min_gap_s = 30.0;
};

/// ATE before/after loop closure and loop TP/FP/FN/precision/recall/F1; writes DIR/eval.json and returns
/// its content. Throws InputError for a folder that is not a results folder or has no ground truth.
nlohmann::json EvaluateRunFolder(const EvalRunArgs& args);

}  // namespace pgff::cli

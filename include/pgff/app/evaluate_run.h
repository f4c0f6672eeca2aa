// `pgff eval run` as a library function, so that `pgff bench` and `pgff demo` evaluate a results folder
// exactly as a user's `pgff eval run DIR` does: ATE and drift before loop closure (odometry_tum.txt) and
// after (trajectory_tum.txt), loop precision / recall / F1 with the paper's 2 m / 5 deg rule
// (eval/loop_metrics.h), written to DIR/eval.json.
//
// Ground truth: `gt` a TUM file (matched by stamp), a KITTI poses file (pose k = frame k), or a simulator
// folder (its gt_scan_end_tum.txt and loops_gt.csv); empty: the run's input when it was a simulator
// folder. True revisits come from loops_gt.csv when there is one, else from the ground-truth poses
// (loop_radius_m, loop_min_gap_s, as the simulator computes them).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace pgff {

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

}  // namespace pgff

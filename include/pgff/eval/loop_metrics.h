// Loop closure precision / recall / F1 with the paper's rule (section 4): a committed loop is a true
// positive when its relative pose T_match_query is within 2 m and 5 deg of the ground truth's.
//
// Recall is counted over revisit events, not frames: the ground truth lists one row per revisiting query
// frame (common/loop_truth.h), and a stretch of consecutive query frames (gaps of at most max_event_gap
// frames) is one event, found when a true-positive loop's query frame falls inside it. A closure commits
// one keyframe pair per place, so counting frames would make recall depend on the keyframe spacing.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/loop_truth.h"

namespace pgff::eval {

struct CommittedLoop {
  int hypothesis_id = -1;
  std::size_t query_frame = 0, match_frame = 0;
  Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
};

struct LoopMetricsParams {
  double max_translation_error_m = 2.0;  ///< paper: 2 m
  double max_rotation_error_deg = 5.0;   ///< paper: 5 deg
  std::size_t max_event_gap = 10;        ///< query frames further apart start a new revisit event
};

struct LoopVerdict {
  int hypothesis_id = -1;
  double translation_error_m = 0.0, rotation_error_deg = 0.0;
  bool true_positive = false;
  std::string note;  ///< e.g. "no ground truth at the match frame"
};

struct LoopMetrics {
  int committed = 0, true_positives = 0, false_positives = 0;
  int events = 0, events_found = 0;
  double precision = 0.0, recall = 0.0, f1 = 0.0;  ///< precision 1 and recall 0 when nothing was committed
  std::vector<LoopVerdict> verdicts;
};

/// gt_by_frame: T_world_body of every frame index (nullopt where the ground truth has none).
LoopMetrics EvaluateLoops(const std::vector<CommittedLoop>& loops, const std::vector<LoopTruth>& truth,
                          const std::vector<std::optional<Eigen::Isometry3d>>& gt_by_frame,
                          const LoopMetricsParams& params = {});

}  // namespace pgff::eval

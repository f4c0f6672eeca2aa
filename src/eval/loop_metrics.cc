#include "pgff/eval/loop_metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace pgff::eval {

namespace {

struct Event {
  std::size_t first = 0, last = 0;
  bool found = false;
};

std::vector<Event> RevisitEvents(std::vector<LoopTruth> truth, std::size_t max_gap) {
  std::sort(truth.begin(), truth.end(),
            [](const LoopTruth& a, const LoopTruth& b) { return a.query < b.query; });
  std::vector<Event> events;
  for (const LoopTruth& t : truth) {
    if (events.empty() || t.query > events.back().last + max_gap) {
      events.push_back({t.query, t.query, false});
    } else {
      events.back().last = t.query;
    }
  }
  return events;
}

LoopVerdict Judge(const CommittedLoop& loop, const std::vector<std::optional<Eigen::Isometry3d>>& gt,
                  const LoopMetricsParams& params) {
  LoopVerdict v;
  v.hypothesis_id = loop.hypothesis_id;
  const auto at = [&gt](std::size_t f) { return f < gt.size() ? gt[f] : std::nullopt; };
  const auto gt_query = at(loop.query_frame), gt_match = at(loop.match_frame);
  if (!gt_query || !gt_match) {
    v.note = "no ground truth at the query or match frame";
    return v;
  }
  const Eigen::Isometry3d T_true = gt_match->inverse() * *gt_query;
  const Eigen::Isometry3d E = T_true.inverse() * loop.T_match_query;
  v.translation_error_m = E.translation().norm();
  v.rotation_error_deg = Eigen::AngleAxisd(E.linear()).angle() * 180.0 / std::numbers::pi;
  v.true_positive = v.translation_error_m < params.max_translation_error_m &&
                    v.rotation_error_deg < params.max_rotation_error_deg;
  return v;
}

}  // namespace

LoopMetrics EvaluateLoops(const std::vector<CommittedLoop>& loops, const std::vector<LoopTruth>& truth,
                          const std::vector<std::optional<Eigen::Isometry3d>>& gt_by_frame,
                          const LoopMetricsParams& params) {
  LoopMetrics m;
  std::vector<Event> events = RevisitEvents(truth, params.max_event_gap);
  for (const CommittedLoop& loop : loops) {
    LoopVerdict v = Judge(loop, gt_by_frame, params);
    ++m.committed;
    if (v.true_positive) {
      ++m.true_positives;
      for (Event& e : events) {
        if (loop.query_frame + params.max_event_gap >= e.first &&
            loop.query_frame <= e.last + params.max_event_gap) {
          e.found = true;
        }
      }
    } else {
      ++m.false_positives;
    }
    m.verdicts.push_back(v);
  }
  m.events = static_cast<int>(events.size());
  m.events_found =
      static_cast<int>(std::count_if(events.begin(), events.end(), [](const Event& e) { return e.found; }));
  m.precision = m.committed > 0 ? static_cast<double>(m.true_positives) / m.committed : 1.0;
  m.recall = m.events > 0 ? static_cast<double>(m.events_found) / m.events : 0.0;
  m.f1 = m.precision + m.recall > 0 ? 2 * m.precision * m.recall / (m.precision + m.recall) : 0.0;
  return m;
}

}  // namespace pgff::eval

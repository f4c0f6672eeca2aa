// Audit trail and statistics of LoopCloser (loops.csv, DESIGN.md section 5).
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "pgff/common/error.h"
#include "pgff/loop/loop_closer.h"

namespace pgff {

namespace {

// RFC 4180 quoting when a field holds a comma, quote or newline.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string PosteriorHistory(const Hypothesis& h) {
  std::string out;
  for (const PosteriorSample& s : h.history) {
    if (!out.empty()) out += ';';
    out += fmt::format("{}:{:.6g}", s.frame, s.posterior);
  }
  return out;
}

}  // namespace

std::string LoopCloser::LoopsCsv() const {
  std::string csv =
      "id,query_frame,match_frame,query_keyframe,match_keyframe,created_frame,descriptor_score,yaw_guess_deg,"
      "fitness,rmse_m,status,reason,resolved_frame,posterior_history\n";
  for (const LoopCandidateRecord& r : records_) {
    std::string status = r.status, reason = r.reason, history;
    int resolved = r.created_frame;
    if (r.has_hypothesis) {
      const Hypothesis& h = manager_.Get(r.id);
      status = ToString(h.status);
      reason = h.reason;
      resolved = h.resolved_frame;
      history = PosteriorHistory(h);
    }
    csv += fmt::format("{},{},{},{},{},{},{:.4f},{:.2f},{:.4f},{:.4f},{},{},{},{}\n", r.id, r.query_frame,
                       r.match_frame, r.query_keyframe, r.match_keyframe, r.created_frame, r.descriptor_score,
                       r.yaw_guess_rad * 180.0 / std::numbers::pi, r.fitness, r.rmse_m, status,
                       CsvField(reason), resolved, history);
  }
  return csv;
}

void LoopCloser::WriteLoopsCsv(const std::string& path) const {
  std::ofstream file(path, std::ios::binary);
  if (!file) throw RuntimeError(fmt::format("{}: cannot open for writing", path));
  file << LoopsCsv();
  if (!file) throw RuntimeError(fmt::format("{}: write failed", path));
}

LoopCloserStats LoopCloser::Stats() const {
  LoopCloserStats s = counts_;
  for (const auto& [id, h] : manager_.All()) {
    switch (h.status) {
      case HypothesisStatus::kCommitted:
        ++s.committed;
        break;
      case HypothesisStatus::kRejected:
        ++s.rejected;
        break;
      case HypothesisStatus::kPruned:
        ++s.pruned;
        break;
      case HypothesisStatus::kExpired:
        ++s.expired;
        break;
      case HypothesisStatus::kPending:
        ++s.pending;
        break;
    }
  }
  if (s.frames > 0) {
    s.mean_active_hypotheses = sum_active_ / s.frames;
    s.mean_on_frame_ms = sum_on_frame_ms_ / s.frames;
  }
  if (s.keyframes > 0) s.mean_add_keyframe_ms = sum_add_keyframe_ms_ / s.keyframes;
  if (deferred_commits_ > 0) s.mean_frames_to_commit = sum_frames_to_commit_ / deferred_commits_;
  if (timed_commits_ > 0) s.mean_seconds_to_commit = sum_seconds_to_commit_ / timed_commits_;
  return s;
}

}  // namespace pgff

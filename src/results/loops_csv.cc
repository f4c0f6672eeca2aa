#include "pgff/results/loops_csv.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "pgff/common/csv.h"
#include "pgff/common/error.h"
#include "pgff/results/atomic_file.h"
#include "text_fields.h"

namespace pgff::results {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLoopsHeader =
    "id,query_frame,match_frame,query_keyframe,match_keyframe,created_frame,descriptor_score,yaw_guess_deg,"
    "fitness,rmse_m,status,reason,resolved_frame,posterior_history\n";
constexpr const char* kLoopEdgesHeader =
    "hypothesis_id,query_frame,match_frame,query_keyframe,match_keyframe,commit_frame,tx,ty,tz,qx,qy,qz,qw\n";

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

std::string LoopsRow(const LoopCandidateRecord& r, const HypothesisManager& hypotheses) {
  std::string status = r.status, reason = r.reason, history;
  int resolved = r.created_frame;
  if (r.has_hypothesis) {
    const Hypothesis& h = hypotheses.Get(r.id);
    status = ToString(h.status);
    reason = h.reason;
    resolved = h.resolved_frame;
    history = PosteriorHistory(h);
  }
  return fmt::format("{},{},{},{},{},{},{:.4f},{:.2f},{:.4f},{:.4f},{},{},{},{}\n", r.id, r.query_frame,
                     r.match_frame, r.query_keyframe, r.match_keyframe, r.created_frame, r.descriptor_score,
                     r.yaw_guess_rad * 180.0 / std::numbers::pi, r.fitness, r.rmse_m, status,
                     CsvField(reason), resolved, history);
}

std::vector<std::pair<long, double>> ParseHistory(const std::string& text) {
  std::vector<std::pair<long, double>> history;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(';', begin), text.size());
    const std::string pair = text.substr(begin, end - begin);
    begin = end + 1;
    const auto colon = pair.find(':');
    if (colon == std::string::npos) continue;
    const long frame = ParseLong(pair.substr(0, colon));
    const double posterior = ParseNumber(pair.substr(colon + 1));
    if (frame >= 0 && std::isfinite(posterior)) history.emplace_back(frame, posterior);
  }
  return history;
}

}  // namespace

std::string LoopsCsv(const std::vector<LoopCandidateRecord>& records, const HypothesisManager& hypotheses) {
  std::string csv = kLoopsHeader;
  for (const LoopCandidateRecord& r : records) csv += LoopsRow(r, hypotheses);
  return csv;
}

std::string LoopsCsv(const LoopCloser* closer) {
  return closer == nullptr ? std::string(kLoopsHeader) : LoopsCsv(closer->Records(), closer->Hypotheses());
}

void WriteLoopsCsv(const fs::path& path, const LoopCloser* closer) {
  WriteFileAtomic(path, LoopsCsv(closer));
}

std::vector<LoopRecord> ReadLoopsCsv(const fs::path& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0) return {};
  const CsvTable csv = ReadCsvTable(path);
  const auto col = [&csv](const char* name) { return csv.Column(name); };
  const int c_id = col("id"), c_q = col("query_frame"), c_m = col("match_frame"),
            c_created = col("created_frame"), c_score = col("descriptor_score"), c_yaw = col("yaw_guess_deg"),
            c_fit = col("fitness"), c_rmse = col("rmse_m"), c_status = col("status"),
            c_reason = col("reason"), c_resolved = col("resolved_frame"),
            c_history = col("posterior_history");
  if (c_q < 0 || c_m < 0 || c_status < 0)
    throw InputError(
        fmt::format("{}:1: expected columns query_frame, match_frame and status", path.string()));
  std::vector<LoopRecord> loops;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    auto get = [&csv, k](int c) { return csv.Field(k, c); };
    LoopRecord r;
    r.id = c_id >= 0 ? ParseLong(get(c_id)) : static_cast<long>(loops.size());
    r.query_frame = ParseLong(get(c_q));
    r.match_frame = ParseLong(get(c_m));
    r.created_frame = ParseLong(get(c_created));
    r.resolved_frame = ParseLong(get(c_resolved));
    r.descriptor_score = ParseNumber(get(c_score));
    r.yaw_guess_deg = ParseNumber(get(c_yaw));
    r.fitness = ParseNumber(get(c_fit));
    r.rmse_m = ParseNumber(get(c_rmse));
    r.status = get(c_status);
    r.reason = get(c_reason);
    r.posterior_history = ParseHistory(get(c_history));
    if (r.query_frame < 0 || r.match_frame < 0) {
      throw InputError(fmt::format("{}:{}: query_frame and match_frame must be frame indices", path.string(),
                                   csv.line_numbers[k]));
    }
    loops.push_back(std::move(r));
  }
  return loops;
}

std::string LoopEdgesCsv(const std::vector<LoopEdgeRecord>& edges) {
  std::string csv = kLoopEdgesHeader;
  for (const LoopEdgeRecord& e : edges) {
    const Eigen::Vector3d t = e.T_match_query.translation();
    const Eigen::Quaterniond q(e.T_match_query.linear());
    csv += fmt::format("{},{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.9f},{:.9f},{:.9f},{:.9f}\n",
                       e.hypothesis_id, e.query_frame, e.match_frame, e.query_keyframe, e.match_keyframe,
                       e.commit_frame, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  }
  return csv;
}

void WriteLoopEdgesCsv(const fs::path& path, const std::vector<LoopEdgeRecord>& edges) {
  WriteFileAtomic(path, LoopEdgesCsv(edges));
}

std::vector<LoopEdgeRecord> ReadLoopEdgesCsv(const fs::path& path) {
  std::vector<LoopEdgeRecord> edges;
  if (!fs::exists(path)) return edges;
  const CsvTable csv = ReadCsvTable(path);
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const auto number = [&](int column) { return csv.Number(k, column); };
    LoopEdgeRecord e;
    e.hypothesis_id = static_cast<int>(csv.Integer(k, 0));
    e.query_frame = static_cast<std::size_t>(csv.Integer(k, 1));
    e.match_frame = static_cast<std::size_t>(csv.Integer(k, 2));
    e.query_keyframe = static_cast<int>(csv.Integer(k, 3));
    e.match_keyframe = static_cast<int>(csv.Integer(k, 4));
    e.commit_frame = static_cast<int>(csv.Integer(k, 5));
    const Eigen::Quaterniond q(number(12), number(9), number(10), number(11));
    e.T_match_query.linear() = q.normalized().toRotationMatrix();
    e.T_match_query.translation() = Eigen::Vector3d(number(6), number(7), number(8));
    edges.push_back(e);
  }
  return edges;
}

}  // namespace pgff::results

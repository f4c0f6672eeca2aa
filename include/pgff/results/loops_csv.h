// loops.csv and loop_edges.csv of a results folder (DESIGN.md 5): the loop closer's audit trail and the
// committed loop edges. The loop module keeps its records as data (LoopCloser::Records, Hypotheses); the
// text is made here, and read back here.
//
//   loops.csv       id,query_frame,match_frame,query_keyframe,match_keyframe,created_frame,descriptor_score,
//                   yaw_guess_deg,fitness,rmse_m,status,reason,resolved_frame,posterior_history
//                   (posterior_history: "frame:posterior" pairs separated by ';')
//   loop_edges.csv  hypothesis_id,query_frame,match_frame,query_keyframe,match_keyframe,commit_frame,
//                   tx,ty,tz,qx,qy,qz,qw  (T_match_query: the query keyframe's body in the match keyframe's
//                   body frame; m, unit quaternion)
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pgff/loop/loop_closer.h"

namespace pgff::results {

/// loops.csv of candidate records: a record with a hypothesis takes its status, reason, resolved frame and
/// posterior history from `hypotheses`.
std::string LoopsCsv(const std::vector<LoopCandidateRecord>& records, const HypothesisManager& hypotheses);
/// loops.csv of the closer's records; the header only when closer is nullptr (loop closure off).
std::string LoopsCsv(const LoopCloser* closer);
/// Writes LoopsCsv(closer) atomically; throws RuntimeError naming the path when it cannot.
void WriteLoopsCsv(const std::filesystem::path& path, const LoopCloser* closer);

/// One row of loops.csv as read back.
struct LoopRecord {
  long id = -1;
  long query_frame = -1, match_frame = -1;
  long created_frame = -1, resolved_frame = -1;
  double descriptor_score = 0, yaw_guess_deg = 0, fitness = 0, rmse_m = 0;
  std::string status, reason;
  std::vector<std::pair<long, double>> posterior_history;  ///< (frame, posterior)
};

/// Reads loops.csv (columns by header name; an empty file has no rows). Throws InputError naming the file
/// and line for missing columns or rows without frame indices.
std::vector<LoopRecord> ReadLoopsCsv(const std::filesystem::path& path);

/// One committed loop edge (a row of loop_edges.csv).
struct LoopEdgeRecord {
  int hypothesis_id = -1;
  int query_keyframe = -1, match_keyframe = -1;
  std::size_t query_frame = 0, match_frame = 0;  ///< sequence frame indices of the two keyframes
  int commit_frame = -1;
  Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
};

std::string LoopEdgesCsv(const std::vector<LoopEdgeRecord>& edges);
/// Writes LoopEdgesCsv(edges) atomically; throws RuntimeError naming the path when it cannot.
void WriteLoopEdgesCsv(const std::filesystem::path& path, const std::vector<LoopEdgeRecord>& edges);
/// Reads loop_edges.csv; no file is no edges. Throws InputError naming the file, line and column for a
/// field that is not a number.
std::vector<LoopEdgeRecord> ReadLoopEdgesCsv(const std::filesystem::path& path);

}  // namespace pgff::results

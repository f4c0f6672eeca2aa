// `pgff merge DIR... --out MERGED` (issue 24): a multi-session map from results folders.
//   1. each folder's keyframes and scans (session.h);
//   2. inter-session loops for every pair of sessions (cross_session.h), kept only with consistent support;
//   3. connected components of sessions joined by kept loops; one pose graph per component over all its
//      sessions (each session's consecutive keyframe edges from its own trajectory, the drift model of a
//      run, plus the inter-session loop edges), the component's first session fixed;
//   4. outputs: map.ply with a `session` attribute, one TUM trajectory per session in its component's
//      frame, merge.json, report.txt.
// A session that shares no verified place with the first one stays in its own frame, in its own
// component, reported as disconnected: never forced together.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pgff/merge/cross_session.h"
#include "pgff/merge/session.h"

namespace pgff::merge {

struct SessionResult {
  int component = 0;  ///< 0: the first session's
  /// T_first_session: this session's world frame in the first session's, when connected to it.
  std::optional<Eigen::Isometry3d> T_first_session;
  /// T_root_session within its own component (identity for the component's first session).
  Eigen::Isometry3d T_root_session = Eigen::Isometry3d::Identity();
  Trajectory trajectory;                           ///< every frame, component frame
  std::vector<Eigen::Isometry3d> keyframe_poses;  ///< optimised, component frame
};

struct MergeResult {
  std::vector<SessionResult> sessions;
  std::vector<InterSessionLoop> loops;         ///< every verified inter-session loop, accepted or not
  std::vector<PairMatchStats> pairs;           ///< one per session pair (a < b), in loop order
  int clouds_prepared = 0;                     ///< registration clouds made (SessionIndex)
  int refinement_clouds_prepared = 0;          ///< refinement clouds made (SessionIndex)
  std::vector<std::vector<int>> components;    ///< session indices, first session's component first
  double load_s = 0.0, match_s = 0.0, graph_s = 0.0, total_s = 0.0;
  double refine_s = 0.0;  ///< the loop refinement's part of match_s
};

/// Steps 2-3 on loaded sessions (no I/O). The first session's parameters drive place recognition.
/// Throws InputError when params are invalid (MergeParams::Validate).
MergeResult MergeLoadedSessions(const std::vector<MergeSession>& sessions, const MergeParams& params);

/// Loads, merges and writes MERGED/. Throws InputError (a folder or its input is broken) or RuntimeError
/// (MERGED cannot be written); fewer than two folders is an InputError.
MergeResult MergeFolders(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out,
                         const MergeParams& params = {});

/// The merge.json document.
nlohmann::json MergeJson(const std::vector<MergeSession>& sessions, const MergeResult& result);

/// Writes map.ply, trajectory_<k>_<name>_tum.txt, merge.json and report.txt into out.
void WriteMergeOutputs(const std::vector<MergeSession>& sessions, const MergeResult& result,
                       const std::filesystem::path& out);

/// File name of session k's trajectory in MERGED/.
std::string SessionTrajectoryName(int k, const MergeSession& session);

}  // namespace pgff::merge

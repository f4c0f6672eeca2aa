// Step 4 of merge.h: MERGED/ (map.ply, trajectories, merge.json, report.txt) and MergeFolders.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/mapping/global_map.h"
#include "pgff/merge/merge.h"
#include "pgff/results/atomic_file.h"
#include "pgff/results/ply.h"

namespace pgff::merge {

namespace {

namespace fs = std::filesystem;

nlohmann::json PoseJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d t = T.translation();
  return {{"t_m", {t.x(), t.y(), t.z()}},
          {"q_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"yaw_deg", std::atan2(T.linear()(1, 0), T.linear()(0, 0)) * 180.0 / std::numbers::pi}};
}

nlohmann::json LoopJson(const InterSessionLoop& l, const std::vector<MergeSession>& sessions) {
  return {{"session_a", l.session_a},
          {"session_b", l.session_b},
          {"keyframe_a", l.keyframe_a},
          {"keyframe_b", l.keyframe_b},
          {"stamp_a_ns", sessions[l.session_a].KeyframeStamp(l.keyframe_a)},
          {"stamp_b_ns", sessions[l.session_b].KeyframeStamp(l.keyframe_b)},
          {"descriptor_score", l.descriptor_score},
          {"fitness", l.fitness},
          {"rmse_m", l.rmse_m},
          {"support", l.support},
          {"accepted", l.accepted},
          {"reason", l.reason},
          {"T_a_b", PoseJson(l.T_a_b)},
          {"T_worldA_worldB", PoseJson(l.T_worldA_worldB)}};
}

nlohmann::json PairJson(const PairMatchStats& p) {
  return {{"session_a", p.session_a},
          {"session_b", p.session_b},
          {"queries", p.queries},
          {"candidates", p.candidates},
          {"skipped_margin", p.skipped_margin},
          {"skipped_query_cap", p.skipped_query_cap},
          {"skipped_pair_cap", p.skipped_pair_cap},
          {"verifications", p.verifications},
          {"verified", p.verified},
          {"accepted", p.accepted},
          {"refined", p.refined}};
}

// Each session's keyframes at their merged poses, voxelised per session (one GlobalMap each, so that no
// voxel mixes sessions), concatenated with the attributes all sessions have plus `session`.
AttributedCloud MergedMap(const std::vector<MergeSession>& sessions, const MergeResult& result) {
  std::vector<AttributedCloud> clouds;
  for (std::size_t s = 0; s < sessions.size(); ++s) {
    GlobalMap map(sessions[s].params.global_map);
    map.Build(sessions[s].scans, result.sessions[s].keyframe_poses);
    clouds.push_back(map.ToCloud());
  }
  AttributedCloud merged;
  for (const PointAttribute& a : clouds.front().attributes) {
    bool everywhere = true;
    for (const AttributedCloud& c : clouds) everywhere = everywhere && c.Find(a.name) != nullptr;
    if (everywhere && a.name != "session") merged.attributes.push_back({a.name, {}});
  }
  PointAttribute session{"session", {}};
  for (std::size_t s = 0; s < clouds.size(); ++s) {
    merged.points.insert(merged.points.end(), clouds[s].points.begin(), clouds[s].points.end());
    for (PointAttribute& a : merged.attributes) {
      const std::vector<float>& v = *clouds[s].Find(a.name);
      a.values.insert(a.values.end(), v.begin(), v.end());
    }
    session.values.insert(session.values.end(), clouds[s].Size(), static_cast<float>(s));
  }
  merged.attributes.push_back(std::move(session));
  return merged;
}

std::string ReportText(const std::vector<MergeSession>& sessions, const MergeResult& result) {
  std::string text = fmt::format(
      "pgff merge: {} sessions, {} components, {:.1f} s (load {:.1f} s, place "
      "recognition {:.1f} s of which loop refinement {:.1f} s, pose graph {:.2f} s)\n\n",
      sessions.size(), result.components.size(), result.total_s, result.load_s, result.match_s,
      result.refine_s, result.graph_s);
  for (std::size_t s = 0; s < sessions.size(); ++s) {
    const SessionResult& r = result.sessions[s];
    text += fmt::format("session {} {}: {} keyframes, component {}, {}\n", s, sessions[s].name,
                        sessions[s].scans.size(), r.component,
                        r.T_first_session ? "aligned to session 0" : "DISCONNECTED (own frame)");
    if (r.T_first_session) {
      const nlohmann::json p = PoseJson(*r.T_first_session);
      text += fmt::format("    T_first_session: t = [{:.3f}, {:.3f}, {:.3f}] m, yaw {:.2f} deg\n",
                          p["t_m"][0].get<double>(), p["t_m"][1].get<double>(), p["t_m"][2].get<double>(),
                          p["yaw_deg"].get<double>());
    }
  }
  text += "\npairs (registered / verified / accepted / refined inter-session loops):\n";
  for (const PairMatchStats& p : result.pairs) {
    std::string reason;
    for (const InterSessionLoop& l : result.loops) {
      if (l.session_a == p.session_a && l.session_b == p.session_b && !l.accepted && reason.empty()) reason = l.reason;
    }
    text +=
        fmt::format("  {} - {}: {} / {} / {} / {}{}\n", p.session_a, p.session_b, p.verifications, p.verified,
                    p.accepted, p.refined, p.accepted == 0 && !reason.empty() ? " (" + reason + ")" : "");
  }
  return text;
}

}  // namespace

std::string SessionTrajectoryName(int k, const MergeSession& session) {
  return fmt::format("trajectory_{}_{}_tum.txt", k, session.name);
}

nlohmann::json MergeJson(const std::vector<MergeSession>& sessions, const MergeResult& result) {
  nlohmann::json j;
  j["format"] = "pgff-merge";
  j["frame"] = "world frame of session 0 (component 0); other components keep their first session's frame";
  for (std::size_t s = 0; s < sessions.size(); ++s) {
    const SessionResult& r = result.sessions[s];
    nlohmann::json e = {{"index", s},
                        {"name", sessions[s].name},
                        {"folder", sessions[s].dir.string()},
                        {"input", sessions[s].input},
                        {"keyframes", sessions[s].scans.size()},
                        {"frames", sessions[s].trajectory.Size()},
                        {"component", r.component},
                        {"connected_to_first", r.T_first_session.has_value()},
                        {"trajectory", SessionTrajectoryName(static_cast<int>(s), sessions[s])},
                        {"T_component_session", PoseJson(r.T_root_session)}};
    e["T_first_session"] = r.T_first_session ? PoseJson(*r.T_first_session) : nlohmann::json(nullptr);
    j["sessions"].push_back(e);
  }
  j["components"] = result.components;
  j["inter_session_loops"] = nlohmann::json::array();
  for (const InterSessionLoop& l : result.loops) j["inter_session_loops"].push_back(LoopJson(l, sessions));
  j["pairs"] = nlohmann::json::array();
  for (const PairMatchStats& p : result.pairs) j["pairs"].push_back(PairJson(p));
  j["registration_clouds_prepared"] = result.clouds_prepared;
  j["refinement_clouds_prepared"] = result.refinement_clouds_prepared;
  j["timing_s"] = {{"load", result.load_s},
                   {"place_recognition", result.match_s},
                   {"loop_refinement", result.refine_s},
                   {"pose_graph", result.graph_s},
                   {"total", result.total_s}};
  return j;
}

void WriteMergeOutputs(const std::vector<MergeSession>& sessions, const MergeResult& result, const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw RuntimeError(fmt::format("{}: cannot create the folder: {}", out.string(), ec.message()));
  results::WritePly(out / "map.ply", MergedMap(sessions, result));
  for (std::size_t s = 0; s < sessions.size(); ++s)
    WriteTum(out / SessionTrajectoryName(static_cast<int>(s), sessions[s]), result.sessions[s].trajectory);
  results::WriteFileAtomic(out / "merge.json", MergeJson(sessions, result).dump(2) + "\n");
  results::WriteFileAtomic(out / "report.txt", ReportText(sessions, result));
}

MergeResult MergeFolders(const std::vector<fs::path>& dirs, const fs::path& out, const MergeParams& params) {
  if (dirs.size() < 2) throw InputError(fmt::format("merge needs at least two results folders (got {})", dirs.size()));
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<MergeSession> sessions;
  for (const fs::path& d : dirs) sessions.push_back(LoadMergeSession(d));
  const auto t1 = std::chrono::steady_clock::now();
  MergeResult result = MergeLoadedSessions(sessions, params);
  result.load_s = std::chrono::duration<double>(t1 - t0).count();
  result.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteMergeOutputs(sessions, result, out);
  return result;
}

}  // namespace pgff::merge

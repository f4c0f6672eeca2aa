// Steps 2 and 3 of merge.h: inter-session loops, components, one pose graph per component.
#include <fmt/format.h>

#include <chrono>
#include <map>
#include <numeric>

#include "pgff/common/error.h"
#include "pgff/graph/frame_correction.h"
#include "pgff/graph/pose_graph.h"
#include "pgff/merge/merge.h"

namespace pgff::merge {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Components in order of their first session; T_root_session from the accepted loops' alignments
// (breadth first over the pairs; the graph refines them).
std::vector<std::vector<int>> Components(const std::vector<InterSessionLoop>& loops, int n,
                                         std::vector<SessionResult>& results) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const InterSessionLoop& l : loops) {
    if (l.accepted) parent[Find(parent, l.session_b)] = Find(parent, l.session_a);
  }
  std::map<int, int> component_of_root;
  std::vector<std::vector<int>> components;
  for (int s = 0; s < n; ++s) {
    const int root = Find(parent, s);
    if (!component_of_root.count(root)) {
      component_of_root[root] = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[component_of_root[root]].push_back(s);
    results[s].component = component_of_root[root];
  }
  for (const std::vector<int>& c : components) {
    std::vector<bool> placed(n, false);
    placed[c.front()] = true;
    for (bool grew = true; grew;) {
      grew = false;
      for (const InterSessionLoop& l : loops) {
        if (!l.accepted || placed[l.session_a] == placed[l.session_b]) continue;
        if (placed[l.session_a]) {
          results[l.session_b].T_root_session = results[l.session_a].T_root_session * l.T_worldA_worldB;
          placed[l.session_b] = true;
        } else {
          results[l.session_a].T_root_session = results[l.session_b].T_root_session * l.T_worldA_worldB.inverse();
          placed[l.session_a] = true;
        }
        grew = true;
      }
    }
  }
  return components;
}

// The run's odometry edge between keyframes k-1 and k; the drift model for a folder without covariances.
lie::Matrix6d SessionEdgeInformation(const MergeSession& session, std::size_t k, const Eigen::Isometry3d& T_i_j) {
  if (session.keyframe_covariances_xi.empty()) {
    MappingSessionParams drift = session.params;
    drift.pose_graph.odometry_edges = OdometryEdgeModel::kDrift;
    return OdometryEdgeInformation(drift, T_i_j, lie::Matrix6d::Zero(), lie::Matrix6d::Zero());
  }
  return OdometryEdgeInformation(session.params, T_i_j, session.keyframe_covariances_xi[k - 1],
                                 session.keyframe_covariances_xi[k]);
}

void OptimiseComponent(const std::vector<int>& component, const std::vector<MergeSession>& sessions,
                       const std::vector<InterSessionLoop>& loops, std::vector<SessionResult>& results) {
  const MappingSessionParams& params = sessions[component.front()].params;
  PoseGraph graph(params.pose_graph);
  std::map<int, int> first_node;  // session -> node id of its keyframe 0
  int next = 0;
  for (int s : component) {
    first_node[s] = next;
    const MergeSession& session = sessions[s];
    for (std::size_t k = 0; k < session.scans.size(); ++k) {
      graph.AddNode(next + static_cast<int>(k), results[s].T_root_session * session.KeyframePose(k));
      if (k == 0) continue;
      const Eigen::Isometry3d T_i_j = session.KeyframePose(k - 1).inverse() * session.KeyframePose(k);
      graph.AddOdometryEdge(next + static_cast<int>(k) - 1, next + static_cast<int>(k), T_i_j,
                            SessionEdgeInformation(session, k, T_i_j));
    }
    next += static_cast<int>(session.scans.size());
  }
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const InterSessionLoop& l = loops[i];
    if (!l.accepted || !first_node.count(l.session_a)) continue;
    graph.AddLoopEdge(first_node[l.session_a] + l.keyframe_a, first_node[l.session_b] + l.keyframe_b, l.T_a_b,
                      l.information, static_cast<int>(i));
  }
  graph.Optimize();  // the smallest id, the component's first session's keyframe 0, stays fixed
  for (int s : component) {
    SessionResult& r = results[s];
    const MergeSession& session = sessions[s];
    r.keyframe_poses.clear();
    for (std::size_t k = 0; k < session.scans.size(); ++k)
      r.keyframe_poses.push_back(graph.Pose(first_node[s] + static_cast<int>(k)));
    if (!r.keyframe_poses.empty()) r.T_root_session = r.keyframe_poses[0] * session.KeyframePose(0).inverse();
    r.trajectory.stamps_ns = session.trajectory.stamps_ns;
    r.trajectory.poses = CorrectFramePoses(session.trajectory.poses, session.keyframe_pose_index, r.keyframe_poses);
  }
}

}  // namespace

MergeResult MergeLoadedSessions(const std::vector<MergeSession>& sessions, const MergeParams& params) {
  const ValidationErrors errors = params.Validate();
  if (!errors.empty()) throw InputError(fmt::format("invalid merge parameters: {}", errors.front()));
  MergeResult result;
  const int n = static_cast<int>(sessions.size());
  result.sessions.resize(n);
  const Clock::time_point t_match = Clock::now();
  const LoopCloserParams& loop = sessions[0].params.loop;
  std::vector<SessionIndex> indices;
  indices.reserve(sessions.size());
  const LoopVerificationParams refinement = RefinementRegistration(loop.verification, params);
  for (const MergeSession& s : sessions) indices.emplace_back(s, loop, refinement);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      PairMatchStats stats;
      std::vector<InterSessionLoop> pair = FindInterSessionLoops(indices[a], a, indices[b], b, loop, params, stats);
      stats.accepted = SelectConsistentLoops(pair, params);
      const Clock::time_point t_refine = Clock::now();
      stats.refined = RefineAcceptedLoops(indices[a], indices[b], pair, loop.verification, params);
      result.refine_s += SecondsSince(t_refine);
      result.pairs.push_back(stats);
      result.loops.insert(result.loops.end(), pair.begin(), pair.end());
    }
  }
  for (const SessionIndex& index : indices) {
    result.clouds_prepared += index.CloudsPrepared();
    result.refinement_clouds_prepared += index.RefinementCloudsPrepared();
  }
  result.match_s = SecondsSince(t_match);
  const Clock::time_point t_graph = Clock::now();
  result.components = Components(result.loops, n, result.sessions);
  for (const std::vector<int>& c : result.components) OptimiseComponent(c, sessions, result.loops, result.sessions);
  for (int s : result.components.front()) result.sessions[s].T_first_session = result.sessions[s].T_root_session;
  result.graph_s = SecondsSince(t_graph);
  return result;
}

}  // namespace pgff::merge

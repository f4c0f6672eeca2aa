// Pose graph over keyframes (issue 6), solved with Ceres. Nodes are T_world_body per keyframe id; an
// edge (i, j, T_i_j, Omega) has the residual
//   r = Log(T_i_j^-1 * T_world_i^-1 * T_world_j)    in xi = [rho; phi] (lie/se3.h),
// whitened as L^T r with Omega = L L^T, so the cost is r^T Omega r / 2. Loop edges get the robust loss of
// PoseGraphParams (they may be wrong), tightened in GNC stages (params.h); odometry edges none. The node with
// the smallest id is held fixed (gauge freedom). Single-threaded by default, which makes Optimize
// deterministic.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "pgff/graph/params.h"
#include "pgff/lie/se3.h"

namespace ceres {
class Problem;
class LossFunctionWrapper;
}  // namespace ceres

namespace pgff {

using KeyframeId = int;

struct PoseGraphEdge {
  KeyframeId i = 0;
  KeyframeId j = 0;
  Eigen::Isometry3d T_i_j = Eigen::Isometry3d::Identity();  ///< measured pose of j in i's frame
  lie::Matrix6d information = lie::Matrix6d::Identity();    ///< [rho; phi] order, SPD
  bool is_loop = false;
  int hypothesis_id = -1;  ///< loop edges: the hypothesis committed
};

struct PoseGraphSummary {
  int iterations = 0;
  double initial_cost = 0.0;  ///< Ceres cost (1/2 sum of robustified squared whitened residuals)
  double final_cost = 0.0;
  double time_ms = 0.0;
  bool converged = false;  ///< Ceres reported CONVERGENCE
  std::string message;     ///< Ceres' termination message
  int num_nodes = 0;
  int num_edges = 0;
  int num_loop_edges = 0;
};

class PoseGraph {
 public:
  explicit PoseGraph(const PoseGraphParams& params = {});

  /// Adds a node (checked: the id is new). The first-added pose is the initial guess.
  void AddNode(KeyframeId id, const Eigen::Isometry3d& T_world_body);
  void SetPose(KeyframeId id, const Eigen::Isometry3d& T_world_body);
  bool HasNode(KeyframeId id) const { return nodes_.count(id) != 0; }
  Eigen::Isometry3d Pose(KeyframeId id) const;
  /// Poses in increasing id order.
  std::vector<Eigen::Isometry3d> PosesInIdOrder() const;
  std::vector<KeyframeId> NodeIds() const;
  std::size_t NumNodes() const { return nodes_.size(); }

  /// Edges between existing nodes (checked), information SPD (checked).
  void AddOdometryEdge(KeyframeId i, KeyframeId j, const Eigen::Isometry3d& T_i_j,
                       const lie::Matrix6d& information);
  void AddLoopEdge(KeyframeId i, KeyframeId j, const Eigen::Isometry3d& T_i_j,
                   const lie::Matrix6d& information, int hypothesis_id);
  /// Removes the loop edges of a hypothesis (e.g. one found wrong later); returns how many.
  std::size_t RemoveLoopEdges(int hypothesis_id);
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }

  /// Log(T_i_j^-1 T_i^-1 T_j) of edge k at the current poses (lie::LogSE3, double).
  lie::Vector6d Residual(std::size_t edge_index) const;
  /// L^T Residual: the vector whose squared norm is the edge's Mahalanobis distance.
  lie::Vector6d WhitenedResidual(std::size_t edge_index) const;

  /// Optimises all poses but the smallest id's (one Ceres solve per GNC stage); writes them back. With fewer
  /// than 2 nodes or no edges it does nothing and returns converged = true.
  PoseGraphSummary Optimize();

 private:
  struct Node {
    Eigen::Quaterniond q_world_body;  ///< Ceres parameter block (x, y, z, w), unit
    Eigen::Vector3d t_world_body;     ///< Ceres parameter block
  };
  void AddEdge(PoseGraphEdge edge);
  void BuildProblem(ceres::Problem& problem, std::vector<ceres::LossFunctionWrapper*>& loop_losses);

  PoseGraphParams params_;
  std::map<KeyframeId, Node> nodes_;  ///< ordered: deterministic problem construction
  std::vector<PoseGraphEdge> edges_;
};

}  // namespace pgff

#include "pgff/graph/pose_graph.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "pgff/common/error.h"
#include "relative_pose_residual.h"

namespace pgff {
namespace {

/// L^T with Omega = L L^T, so that |L^T r|^2 = r^T Omega r.
lie::Matrix6d SqrtInformation(const lie::Matrix6d& information) {
  const Eigen::LLT<lie::Matrix6d> llt(information);
  PGFF_CHECK(llt.info() == Eigen::Success, "edge information is not SPD");
  return llt.matrixL().transpose();
}

/// The robust loss of loop edges at a scale; nullptr is Ceres' plain squared loss.
ceres::LossFunction* MakeLoopLoss(LoopLoss kind, double scale) {
  switch (kind) {
    case LoopLoss::kCauchy:
      return new ceres::CauchyLoss(scale);
    case LoopLoss::kHuber:
      return new ceres::HuberLoss(scale);
    case LoopLoss::kNone:
      return nullptr;
  }
  PGFF_CHECK(false, "loop_loss {} has no loss (Validate first)", static_cast<int>(kind));
  return nullptr;
}

/// The loss scales of the GNC stages, largest first, ending at loop_loss_scale.
std::vector<double> ContinuationScales(const PoseGraphParams& params, bool has_robust_loops) {
  if (!has_robust_loops) return {params.loop_loss_scale};
  std::vector<double> scales;
  for (int k = params.loss_continuation_steps - 1; k >= 0; --k) {
    scales.push_back(params.loop_loss_scale * std::pow(params.loss_continuation_factor, k));
  }
  return scales;
}

ceres::Solver::Options SolverOptions(const PoseGraphParams& params) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = params.max_iterations;
  options.num_threads = params.num_threads;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  // Tighter than Ceres' defaults: the graphs are small and the corrected map should not depend on where
  // the solver happened to stop.
  options.function_tolerance = 1e-10;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-10;
  return options;
}

}  // namespace

PoseGraph::PoseGraph(const PoseGraphParams& params) : params_(params) {
  const ValidationErrors errors = params.Validate();
  PGFF_CHECK(errors.empty(), "invalid PoseGraphParams: {}", fmt::join(errors, "; "));
}

void PoseGraph::AddNode(KeyframeId id, const Eigen::Isometry3d& T_world_body) {
  PGFF_CHECK(!HasNode(id), "pose graph node {} exists", id);
  nodes_.emplace(id,
                 Node{Eigen::Quaterniond(T_world_body.rotation()).normalized(), T_world_body.translation()});
}

void PoseGraph::SetPose(KeyframeId id, const Eigen::Isometry3d& T_world_body) {
  auto it = nodes_.find(id);
  PGFF_CHECK(it != nodes_.end(), "no pose graph node {}", id);
  it->second.q_world_body = Eigen::Quaterniond(T_world_body.rotation()).normalized();
  it->second.t_world_body = T_world_body.translation();
}

Eigen::Isometry3d PoseGraph::Pose(KeyframeId id) const {
  auto it = nodes_.find(id);
  PGFF_CHECK(it != nodes_.end(), "no pose graph node {}", id);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = it->second.q_world_body.toRotationMatrix();
  T.translation() = it->second.t_world_body;
  return T;
}

std::vector<Eigen::Isometry3d> PoseGraph::PosesInIdOrder() const {
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(nodes_.size());
  for (const auto& [id, node] : nodes_) poses.push_back(Pose(id));
  return poses;
}

std::vector<KeyframeId> PoseGraph::NodeIds() const {
  std::vector<KeyframeId> ids;
  ids.reserve(nodes_.size());
  for (const auto& [id, node] : nodes_) ids.push_back(id);
  return ids;
}

void PoseGraph::AddEdge(PoseGraphEdge edge) {
  PGFF_CHECK(HasNode(edge.i) && HasNode(edge.j), "edge {} -> {} between unknown nodes", edge.i, edge.j);
  PGFF_CHECK(edge.i != edge.j, "edge from node {} to itself", edge.i);
  SqrtInformation(edge.information);  // checks SPD now, where the caller can be found
  edges_.push_back(std::move(edge));
}

void PoseGraph::AddOdometryEdge(KeyframeId i, KeyframeId j, const Eigen::Isometry3d& T_i_j,
                                const lie::Matrix6d& information) {
  AddEdge(PoseGraphEdge{i, j, T_i_j, information, false, -1});
}

void PoseGraph::AddLoopEdge(KeyframeId i, KeyframeId j, const Eigen::Isometry3d& T_i_j,
                            const lie::Matrix6d& information, int hypothesis_id) {
  AddEdge(PoseGraphEdge{i, j, T_i_j, information, true, hypothesis_id});
}

std::size_t PoseGraph::RemoveLoopEdges(int hypothesis_id) {
  const auto removed = std::remove_if(edges_.begin(), edges_.end(), [&](const PoseGraphEdge& e) {
    return e.is_loop && e.hypothesis_id == hypothesis_id;
  });
  const auto count = static_cast<std::size_t>(edges_.end() - removed);
  edges_.erase(removed, edges_.end());
  return count;
}

lie::Vector6d PoseGraph::Residual(std::size_t edge_index) const {
  const PoseGraphEdge& e = edges_.at(edge_index);
  return lie::LogSE3(e.T_i_j.inverse() * Pose(e.i).inverse() * Pose(e.j));
}

lie::Vector6d PoseGraph::WhitenedResidual(std::size_t edge_index) const {
  return SqrtInformation(edges_.at(edge_index).information) * Residual(edge_index);
}

PoseGraphSummary PoseGraph::Optimize() {
  PoseGraphSummary summary;
  summary.num_nodes = static_cast<int>(nodes_.size());
  summary.num_edges = static_cast<int>(edges_.size());
  summary.num_loop_edges =
      static_cast<int>(std::count_if(edges_.begin(), edges_.end(), [](const auto& e) { return e.is_loop; }));
  if (nodes_.size() < 2 || edges_.empty()) {
    summary.converged = true;
    summary.message = "nothing to optimise";
    return summary;
  }

  ceres::Problem problem;
  std::vector<ceres::LossFunctionWrapper*> loop_losses;  // owned by the problem
  BuildProblem(problem, loop_losses);
  const bool robust = params_.loop_loss != LoopLoss::kNone && !loop_losses.empty();
  const auto set_scale = [&](double scale) {
    for (auto* loss : loop_losses) loss->Reset(MakeLoopLoss(params_.loop_loss, scale), ceres::TAKE_OWNERSHIP);
  };

  // The initial cost is reported at the final loss scale, so that initial and final costs compare.
  if (robust) set_scale(params_.loop_loss_scale);
  problem.Evaluate(ceres::Problem::EvaluateOptions{}, &summary.initial_cost, nullptr, nullptr, nullptr);

  const auto start = std::chrono::steady_clock::now();
  for (double scale : ContinuationScales(params_, robust)) {
    if (robust) set_scale(scale);
    ceres::Solver::Summary stage;
    ceres::Solve(SolverOptions(params_), &problem, &stage);
    summary.iterations += static_cast<int>(stage.iterations.size());
    summary.final_cost = stage.final_cost;
    summary.converged = stage.termination_type == ceres::CONVERGENCE;
    summary.message = stage.message;
  }
  summary.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  for (auto& [id, node] : nodes_) node.q_world_body.normalize();
  return summary;
}

void PoseGraph::BuildProblem(ceres::Problem& problem, std::vector<ceres::LossFunctionWrapper*>& loop_losses) {
  auto* quaternion_manifold = new ceres::EigenQuaternionManifold;  // owned by the problem
  for (auto& [id, node] : nodes_) {
    problem.AddParameterBlock(node.q_world_body.coeffs().data(), 4, quaternion_manifold);
    problem.AddParameterBlock(node.t_world_body.data(), 3);
  }
  for (const PoseGraphEdge& e : edges_) {
    auto* cost = new ceres::AutoDiffCostFunction<graph_internal::RelativePoseResidual, 6, 4, 3, 4, 3>(
        new graph_internal::RelativePoseResidual(e.T_i_j, SqrtInformation(e.information)));
    ceres::LossFunctionWrapper* loss = nullptr;
    if (e.is_loop && params_.loop_loss != LoopLoss::kNone) {
      loss = new ceres::LossFunctionWrapper(MakeLoopLoss(params_.loop_loss, params_.loop_loss_scale),
                                            ceres::TAKE_OWNERSHIP);
      loop_losses.push_back(loss);
    }
    Node& ni = nodes_.at(e.i);
    Node& nj = nodes_.at(e.j);
    problem.AddResidualBlock(cost, loss, ni.q_world_body.coeffs().data(), ni.t_world_body.data(),
                             nj.q_world_body.coeffs().data(), nj.t_world_body.data());
  }
  // Gauge: hold the smallest id fixed (the first keyframe defines the world frame).
  Node& first = nodes_.begin()->second;
  problem.SetParameterBlockConstant(first.q_world_body.coeffs().data());
  problem.SetParameterBlockConstant(first.t_world_body.data());
}

}  // namespace pgff

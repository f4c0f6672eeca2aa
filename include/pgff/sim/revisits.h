#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "pgff/common/loop_truth.h"

namespace pgff::sim {

/// True revisits along a trajectory: for every frame j, the nearest earlier frame i with
/// |p_j - p_i| <= radius_m and t_j - t_i >= min_gap_s (any heading). At most one row per query frame.
/// Brute force over earlier frames with a coarse grid; O(n) per frame in the worst case.
std::vector<LoopTruth> FindTrueRevisits(const std::vector<Eigen::Isometry3d>& T_world_body,
                                        const std::vector<double>& times_s, double radius_m,
                                        double min_gap_s);

}  // namespace pgff::sim

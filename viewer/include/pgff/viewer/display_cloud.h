// Level of detail for large maps: a voxel subsample that keeps the first point of each occupied voxel
// (deterministic, keeps the points' own attributes), with the voxel size chosen to fit a point budget.
#pragma once

#include <cstddef>
#include <vector>

#include "pgff/mapping/attributed_cloud.h"

namespace pgff::viewer {

/// Indices (ascending) of the first point in each voxel of edge voxel_m (> 0, m).
std::vector<std::size_t> VoxelSubsampleIndices(const AttributedCloud& cloud, double voxel_m);

/// The cloud restricted to `indices`, with every attribute.
AttributedCloud SelectPoints(const AttributedCloud& cloud, const std::vector<std::size_t>& indices);

struct BudgetSubsample {
  AttributedCloud cloud;
  double voxel_m = 0;  ///< 0 when the cloud was within the budget (returned unchanged)
};

/// The cloud unchanged when it has at most `budget` points; else a voxel subsample with at most `budget`
/// points and, where a few bisection steps find it, at least 80 % of it (voxel edge grown from the
/// bounding box until it fits; maps are surfaces, so the count falls with the square of the edge).
BudgetSubsample SubsampleToBudget(const AttributedCloud& cloud, std::size_t budget);

}  // namespace pgff::viewer

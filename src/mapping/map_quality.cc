#include "pgff/mapping/map_quality.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace pgff {

namespace {

// The map's points sorted by cells of the search radius: a k-NN within that radius only needs the 27
// cells around the query. Costs 4 bytes per point (plus the occupied cells), where a double-precision
// copy with a KD-tree cost about 60 and showed in the run's peak memory (issue 21).
class CellGrid {
 public:
  CellGrid(const std::vector<Eigen::Vector3f>& points, double cell_m) : cell_m_(cell_m) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) keyed[i] = {Key(CellOf(points[i])), std::uint32_t(i)};
    std::sort(keyed.begin(), keyed.end());
    order_.resize(keyed.size());
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      order_[i] = keyed[i].second;
      if (i == 0 || keyed[i].first != keyed[i - 1].first)
        cells_.push_back({keyed[i].first, std::uint32_t(i)});
    }
  }

  // Calls visit(point index) for every point in the 27 cells around p.
  template <typename Visit>
  void ForEachNear(const Eigen::Vector3f& p, Visit&& visit) const {
    const Eigen::Vector3i c = CellOf(p);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint64_t key = Key(c + Eigen::Vector3i(dx, dy, dz));
          const auto it = std::lower_bound(cells_.begin(), cells_.end(), Cell{key, 0},
                                           [](const Cell& a, const Cell& b) { return a.key < b.key; });
          if (it == cells_.end() || it->key != key) continue;
          const std::size_t end = (it + 1 == cells_.end()) ? order_.size() : (it + 1)->first;
          for (std::size_t i = it->first; i < end; ++i) visit(order_[i]);
        }
      }
    }
  }

 private:
  struct Cell {
    std::uint64_t key;
    std::uint32_t first;  // first slot in order_
  };
  Eigen::Vector3i CellOf(const Eigen::Vector3f& p) const {
    return (p.cast<double>() / cell_m_).array().floor().cast<int>();
  }
  // 21 bits per coordinate: +-1048 km at 1 m cells, far beyond a map's extent.
  static std::uint64_t Key(const Eigen::Vector3i& c) {
    const auto field = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffffu; };
    return (field(c.x()) << 42) | (field(c.y()) << 21) | field(c.z());
  }

  double cell_m_;
  std::vector<std::uint32_t> order_;
  std::vector<Cell> cells_;
};

// sqrt of the smallest eigenvalue of the neighbourhood's covariance: the RMS distance of its points to
// their best-fit plane.
double PlaneRms(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& neighbours) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const std::uint32_t i : neighbours) mean += points[i].cast<double>();
  mean /= static_cast<double>(neighbours.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const std::uint32_t i : neighbours) {
    const Eigen::Vector3d d = points[i].cast<double>() - mean;
    covariance += d * d.transpose();
  }
  covariance /= static_cast<double>(neighbours.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, solver.eigenvalues()(0)));
}

}  // namespace

MapResidual ComputeMapResidual(const AttributedCloud& map, const MapResidualParams& params) {
  MapResidual result;
  if (map.Size() < params.neighbours || params.neighbours < 3 || !(params.max_radius_m > 0.0)) return result;
  const CellGrid grid(map.points, params.max_radius_m);
  const std::size_t stride =
      std::max<std::size_t>(1, map.Size() / std::max<std::size_t>(1, params.max_samples));
  const double max_distance2 = params.max_radius_m * params.max_radius_m;
  std::vector<double> residuals;
  std::vector<std::pair<double, std::uint32_t>> near;  // (squared distance, index) within the radius
  std::vector<std::uint32_t> neighbours;
  for (std::size_t k = 0; k < map.Size(); k += stride) {
    const Eigen::Vector3d query = map.points[k].cast<double>();
    near.clear();
    grid.ForEachNear(map.points[k], [&](std::uint32_t i) {
      const double d2 = (map.points[i].cast<double>() - query).squaredNorm();
      if (d2 <= max_distance2) near.emplace_back(d2, i);
    });
    // Fewer than k points within the radius: not a surface patch (the k-th neighbour is too far).
    if (near.size() < params.neighbours) continue;
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(params.neighbours),
                      near.end());
    neighbours.clear();
    for (std::size_t n = 0; n < params.neighbours; ++n) neighbours.push_back(near[n].second);
    residuals.push_back(PlaneRms(map.points, neighbours));
  }
  result.samples = residuals.size();
  if (residuals.empty()) return result;
  result.mean_m = std::accumulate(residuals.begin(), residuals.end(), 0.0) / residuals.size();
  std::nth_element(residuals.begin(), residuals.begin() + residuals.size() / 2, residuals.end());
  result.median_m = residuals[residuals.size() / 2];
  return result;
}

}  // namespace pgff

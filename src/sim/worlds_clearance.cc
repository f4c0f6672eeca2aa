// Clearance queries used while building worlds: footprints, distance to the route, distance to the mesh.
#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"
#include "worlds_internal.h"

namespace pgff::sim::internal {

Footprint Footprint::Around(const Eigen::Vector2d& center, double half_x, double half_y) {
  const Eigen::Vector2d half(half_x, half_y);
  return {center - half, center + half};
}

Footprint Footprint::Grown(double margin_m) const {
  const Eigen::Vector2d m = Eigen::Vector2d::Constant(margin_m);
  return {min_xy - m, max_xy + m};
}

double Footprint::DistanceTo(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = (min_xy - p).cwiseMax(p - max_xy).cwiseMax(Eigen::Vector2d::Zero());
  return d.norm();
}

bool Footprint::Contains(const Eigen::Vector2d& p) const {
  return (p.array() >= min_xy.array()).all() && (p.array() <= max_xy.array()).all();
}

bool Footprint::Overlaps(const Footprint& other, double gap_m) const {
  return (min_xy.array() - gap_m < other.max_xy.array()).all() &&
         (other.min_xy.array() - gap_m < max_xy.array()).all();
}

namespace {

constexpr double kRouteCellM = 5.0;

}  // namespace

RouteXy::RouteXy(const std::vector<RouteWaypoint>& route, double step_m) : step_m_(step_m) {
  PGFF_CHECK(!route.empty() && step_m > 0.0, "RouteXy needs a route");
  samples_.push_back(route.front().position_world.head<2>());
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector2d a = route[i - 1].position_world.head<2>(), b = route[i].position_world.head<2>();
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step_m)));
    for (int j = 1; j <= steps; ++j) samples_.push_back(a + (b - a) * (double(j) / steps));
  }
  extent_ = {samples_.front(), samples_.front()};
  for (const Eigen::Vector2d& p : samples_)
    extent_ = {extent_.min_xy.cwiseMin(p), extent_.max_xy.cwiseMax(p)};
  num_x_ = static_cast<int>(extent_.Size().x() / kRouteCellM) + 1;
  num_y_ = static_cast<int>(extent_.Size().y() / kRouteCellM) + 1;
  cells_.resize(static_cast<std::size_t>(num_x_) * num_y_);
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    const Eigen::Vector2d g = (samples_[k] - extent_.min_xy) / kRouteCellM;
    cells_[static_cast<std::size_t>(g.y()) * num_x_ + static_cast<std::size_t>(g.x())].push_back(
        static_cast<int>(k));
  }
}

// Samples are at most step_m apart, so the true polyline distance is at most step_m / 2 smaller; the
// result is reduced by that to stay conservative.
double RouteXy::DistanceTo(const Footprint& f, double max_m) const {
  const double reach = max_m + step_m_;
  const Footprint query = f.Grown(reach);
  if (!query.Overlaps(extent_, 0.0)) return max_m;
  const auto cell = [&](double v, double lo, int n) {
    return std::clamp(static_cast<int>(std::floor((v - lo) / kRouteCellM)), 0, n - 1);
  };
  const int i0 = cell(query.min_xy.x(), extent_.min_xy.x(), num_x_),
            i1 = cell(query.max_xy.x(), extent_.min_xy.x(), num_x_);
  const int j0 = cell(query.min_xy.y(), extent_.min_xy.y(), num_y_),
            j1 = cell(query.max_xy.y(), extent_.min_xy.y(), num_y_);
  double best = reach;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      for (int k : cells_[static_cast<std::size_t>(j) * num_x_ + i])
        best = std::min(best, f.DistanceTo(samples_[k]));
    }
  }
  return std::min(max_m, std::max(0.0, best - 0.5 * step_m_));
}

MeshClearance::MeshClearance(const TriangleMesh& mesh, double cell_m) : mesh_(mesh), cell_m_(cell_m) {
  PGFF_CHECK(!mesh.vertices.empty() && cell_m > 0.0, "MeshClearance needs a mesh");
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    lo = lo.cwiseMin(v.head<2>().cast<double>());
    hi = hi.cwiseMax(v.head<2>().cast<double>());
  }
  origin_ = lo;
  num_x_ = static_cast<int>((hi.x() - lo.x()) / cell_m) + 1;
  num_y_ = static_cast<int>((hi.y() - lo.y()) / cell_m) + 1;
  cells_.resize(static_cast<std::size_t>(num_x_) * num_y_);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Eigen::Vector2d tlo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), thi = -tlo;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p = mesh.vertices[mesh.triangles[t][k]].head<2>().cast<double>();
      tlo = tlo.cwiseMin(p);
      thi = thi.cwiseMax(p);
    }
    const int i0 = static_cast<int>((tlo.x() - origin_.x()) / cell_m),
              i1 = static_cast<int>((thi.x() - origin_.x()) / cell_m);
    const int j0 = static_cast<int>((tlo.y() - origin_.y()) / cell_m),
              j1 = static_cast<int>((thi.y() - origin_.y()) / cell_m);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i)
        cells_[static_cast<std::size_t>(j) * num_x_ + i].push_back(static_cast<int>(t));
    }
  }
}

double MeshClearance::Distance(const Eigen::Vector3d& p, double max_m) const {
  const auto cell_index = [&](double v, double o, int n) {
    return std::clamp(static_cast<int>(std::floor((v - o) / cell_m_)), 0, n - 1);
  };
  const int i0 = cell_index(p.x() - max_m, origin_.x(), num_x_),
            i1 = cell_index(p.x() + max_m, origin_.x(), num_x_);
  const int j0 = cell_index(p.y() - max_m, origin_.y(), num_y_),
            j1 = cell_index(p.y() + max_m, origin_.y(), num_y_);
  std::vector<int> candidates;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const std::vector<int>& cell = cells_[static_cast<std::size_t>(j) * num_x_ + i];
      candidates.insert(candidates.end(), cell.begin(), cell.end());
    }
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  double best = max_m;
  for (int t : candidates) {
    const Eigen::Vector3i& tri = mesh_.triangles[t];
    best = std::min(best, PointTriangleDistance(p, mesh_.vertices[tri[0]].cast<double>(),
                                                mesh_.vertices[tri[1]].cast<double>(),
                                                mesh_.vertices[tri[2]].cast<double>()));
  }
  return best;
}

}  // namespace pgff::sim::internal

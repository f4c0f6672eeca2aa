#include "pgff/features/surprise.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "pgff/map/local_map.h"

namespace pgff {

Descriptor DescriptorFromEigenvalues(double l1, double l2, double l3, double epsilon) {
  const double denominator = l1 + epsilon;
  return Descriptor((l1 - l2) / denominator, (l2 - l3) / denominator, l3 / denominator);  // eqs 4-6
}

double KlSurprise(const Descriptor& a, const Descriptor& abar, double epsilon) {
  double s = 0.0;
  for (int d = 0; d < 3; ++d) {
    if (a[d] > 0.0) s += a[d] * std::log(a[d] / (abar[d] + epsilon));  // eq 7
  }
  return std::max(0.0, s);
}

namespace {

struct KeyHash {
  std::size_t operator()(const Eigen::Vector3i& k) const {
    return static_cast<std::size_t>(k.x()) * 73856093u ^ static_cast<std::size_t>(k.y()) * 19349669u ^
           static_cast<std::size_t>(k.z()) * 83492791u;
  }
};

// Eq 8: running mean descriptor and count per voxel of delta_v.
struct VoxelDescriptorStats {
  Descriptor sum = Descriptor::Zero();
  int count = 0;
  Descriptor Mean() const { return sum / count; }
};
using VoxelTable = std::unordered_map<Eigen::Vector3i, VoxelDescriptorStats, KeyHash>;

Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p, double voxel_m) {
  return (p / voxel_m).array().floor().cast<int>();
}

// Eq 9: Gaussian-weighted, count-weighted mean descriptor over voxels within r_v of voxel v.
Descriptor RegionalMean(const VoxelTable& table, const Eigen::Vector3i& v, const SurpriseParams& p) {
  const int r = p.region_radius_voxels;
  const double inv_two_sigma2 = 1.0 / (2.0 * p.sigma_r_voxels * p.sigma_r_voxels);
  Descriptor numerator = Descriptor::Zero();
  double denominator = 0.0;
  for (int dx = -r; dx <= r; ++dx) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dz = -r; dz <= r; ++dz) {
        const int d2 = dx * dx + dy * dy + dz * dz;
        if (d2 > r * r) continue;  // a ball of radius r_v voxels
        const auto it = table.find(v + Eigen::Vector3i(dx, dy, dz));
        if (it == table.end()) continue;
        const double w = std::exp(-d2 * inv_two_sigma2) * it->second.count;
        numerator += w * it->second.Mean();
        denominator += w;
      }
    }
  }
  return numerator / denominator;  // the point's own voxel is always present
}

// Eqs 3-6 for every point, neighbours from the scan itself.
std::vector<Descriptor> Descriptors(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p,
                                    std::vector<bool>& isolated) {
  LocalMapParams index_params;
  index_params.voxel_size_m = std::max(0.25, p.neighbour_radius_m / 2.0);
  index_params.max_points_per_voxel = 1000;  // an index of the scan, not a density-bounded map
  index_params.min_point_spacing_m = 1e-6;
  index_params.extent_m = 1e9;
  LocalMap index(index_params);
  index.Insert(points);
  std::vector<Descriptor> out(points.size());
  std::vector<Eigen::Vector3d> neighbours;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int n = index.KNearest(points[i], p.k, p.neighbour_radius_m, neighbours);
    if (n < 3) {
      isolated[i] = true;
      out[i] = Descriptor(0.0, 0.0, 1.0);  // no local geometry: counted as scatter, its S is 0
      continue;
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j = 0; j < n; ++j) mean += neighbours[j];
    mean /= n;
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();  // eq 3
    for (int j = 0; j < n; ++j) C.noalias() += (neighbours[j] - mean) * (neighbours[j] - mean).transpose();
    C /= n;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(C, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);  // ascending
    out[i] = DescriptorFromEigenvalues(l[2], l[1], l[0], p.epsilon);
  }
  return out;
}

}  // namespace

SurpriseResult ComputeSurprise(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p) {
  SurpriseResult r;
  std::vector<bool> isolated(points.size(), false);
  r.descriptors = Descriptors(points, p, isolated);
  r.points_without_neighbours = static_cast<std::size_t>(std::count(isolated.begin(), isolated.end(), true));
  VoxelTable table;
  std::vector<Eigen::Vector3i> voxel_of(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    voxel_of[i] = VoxelOf(points[i], p.voxel_size_m);
    VoxelDescriptorStats& s = table[voxel_of[i]];
    s.sum += r.descriptors[i];
    ++s.count;
  }
  std::unordered_map<Eigen::Vector3i, Descriptor, KeyHash> regional_of_voxel;  // eq 9 once per voxel
  r.regional.resize(points.size());
  r.surprise.resize(points.size());
  r.weight.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto it = regional_of_voxel.find(voxel_of[i]);
    if (it == regional_of_voxel.end()) it = regional_of_voxel.emplace(voxel_of[i], RegionalMean(table, voxel_of[i], p)).first;
    r.regional[i] = it->second;
    r.surprise[i] = isolated[i] ? 0.0 : KlSurprise(r.descriptors[i], r.regional[i], p.epsilon);
    r.weight[i] = 1.0 + p.alpha_s * r.surprise[i];  // eq 10
  }
  return r;
}

}  // namespace pgff

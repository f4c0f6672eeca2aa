// LocalMap queries: exact k-NN by Chebyshev rings of voxels, FAST-LIO2's plane fit.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "pgff/map/local_map.h"

namespace pgff {

/// The best candidates so far, sorted by squared distance (insertion sort: k is small, 5 for planes).
/// Until k are held a candidate needs d^2 <= max^2 (inclusive radius); afterwards d^2 < the worst held, so
/// ties keep the candidate seen first and the result depends only on the visiting order.
class LocalMap::Neighbours {
 public:
  Neighbours(int k, double max_distance_m) : k_(std::max(k, 0)) {
    // Slightly generous in float; callers apply the exact radius in double to the few survivors.
    max_squared_ = static_cast<float>(max_distance_m * max_distance_m * (1.0 + 1e-5) + 1e-6);
    if (k_ <= kInline) {
      data_ = inline_.data();
    } else {
      heap_.resize(static_cast<std::size_t>(k_));
      data_ = heap_.data();
    }
  }
  Neighbours(const Neighbours&) = delete;
  Neighbours& operator=(const Neighbours&) = delete;

  int Capacity() const { return k_; }
  int Size() const { return n_; }
  bool Full() const { return n_ == k_; }
  const Neighbour& operator[](int i) const { return data_[i]; }
  void Reset() { n_ = 0; }

  bool Accepts(float squared_distance) const {
    return Full() ? squared_distance < data_[k_ - 1].squared_distance : squared_distance <= max_squared_;
  }
  /// Whether a voxel whose nearest face is sqrt(lower_bound2) away can hold an acceptable candidate.
  bool MayContain(double lower_bound2) const {
    return Full() ? lower_bound2 < data_[k_ - 1].squared_distance : lower_bound2 <= max_squared_;
  }
  void Offer(const Neighbour& c) {
    int i = Full() ? k_ - 1 : n_++;
    while (i > 0 && data_[i - 1].squared_distance > c.squared_distance) {
      data_[i] = data_[i - 1];
      --i;
    }
    data_[i] = c;
  }

 private:
  static constexpr int kInline = 64;
  std::array<Neighbour, kInline> inline_;
  std::vector<Neighbour> heap_;
  Neighbour* data_ = nullptr;
  int k_ = 0;
  int n_ = 0;
  float max_squared_ = 0.0f;
};

namespace {

// Ring 1 in the order faces, edges, corners: roughly nearest first, so the k-th distance shrinks early
// and more of the later voxels are pruned without a hash lookup.
constexpr std::array<std::array<int, 3>, 26> MakeRing1Order() {
  std::array<std::array<int, 3>, 26> order{};
  int n = 0;
  for (int nonzero = 1; nonzero <= 3; ++nonzero) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if ((dx != 0) + (dy != 0) + (dz != 0) == nonzero) order[n++] = {dx, dy, dz};
        }
      }
    }
  }
  return order;
}
constexpr std::array<std::array<int, 3>, 26> kRing1Order = MakeRing1Order();

// Distance along one axis from the query (at `local` in [0, v) inside its voxel) to the voxel `offset`
// voxels away on that axis.
inline double AxisGap(int offset, double local, double voxel_size) {
  if (offset > 0) return std::max(0.0, offset * voxel_size - local);
  if (offset < 0) return std::max(0.0, local + (-offset - 1) * voxel_size);
  return 0.0;
}

// Squared distance from the query to the voxel `offset` voxels away from its own.
inline double LowerBound2(const Eigen::Vector3i& offset, const Eigen::Vector3d& local, double voxel_size) {
  const double gx = AxisGap(offset.x(), local.x(), voxel_size),
               gy = AxisGap(offset.y(), local.y(), voxel_size),
               gz = AxisGap(offset.z(), local.z(), voxel_size);
  return gx * gx + gy * gy + gz * gz;
}

}  // namespace

/// The 26 voxels around the query's own. They span at most 2 blocks per axis; each block is probed once,
/// when first needed. The centre and its neighbours must be in range.
class LocalMap::Ring1 {
 public:
  struct Candidate {
    double lower_bound2;  // squared distance from the query to the voxel
    std::uint32_t slot;
    Eigen::Vector3i voxel;
  };

  Ring1(const LocalMap& map, const Eigen::Vector3i& centre)
      : map_(map),
        centre_(centre),
        first_block_(VoxelBlockIndex::BlockOf(centre - Eigen::Vector3i::Ones())) {}

  std::uint32_t Find(const Eigen::Vector3i& voxel) {
    const Eigen::Vector3i block = VoxelBlockIndex::BlockOf(voxel);
    const Eigen::Vector3i rel = block - first_block_;  // 0 or 1 per axis
    const int i = rel.x() | (rel.y() << 1) | (rel.z() << 2);
    if (!loaded_[i]) {
      cells_[i] = map_.index_.Block(block);
      loaded_[i] = true;
    }
    return cells_[i] == nullptr ? VoxelBlockIndex::kNotFound : cells_[i][VoxelBlockIndex::CellOf(voxel)];
  }

  /// Every occupied neighbour that may still hold an acceptable point, prefetched, sorted by lower bound
  /// (stably on the fixed kRing1Order, so ties scan in the same order every time).
  void Collect(const Eigen::Vector3d& local, const Neighbours& best) {
    // Squared gap to the neighbour voxel per axis and offset -1, 0, +1: the lower bounds without branches.
    const double v = map_.params_.voxel_size_m;
    std::array<std::array<double, 3>, 3> gap2;
    for (int a = 0; a < 3; ++a) {
      const double below = std::max(0.0, local[a]), above = std::max(0.0, v - local[a]);
      gap2[static_cast<std::size_t>(a)] = {below * below, 0.0, above * above};
    }
    for (const auto& o : kRing1Order) {
      const double lower_bound2 = gap2[0][static_cast<std::size_t>(o[0] + 1)] +
                                  gap2[1][static_cast<std::size_t>(o[1] + 1)] +
                                  gap2[2][static_cast<std::size_t>(o[2] + 1)];
      if (!best.MayContain(lower_bound2)) continue;
      const Eigen::Vector3i voxel = centre_ + Eigen::Vector3i(o[0], o[1], o[2]);
      const std::uint32_t slot = Find(voxel);
      if (slot == VoxelBlockIndex::kNotFound) continue;
      __builtin_prefetch(map_.Offsets(slot));
      int j = n_++;
      for (; j > 0 && candidates_[static_cast<std::size_t>(j - 1)].lower_bound2 > lower_bound2; --j) {
        candidates_[static_cast<std::size_t>(j)] = candidates_[static_cast<std::size_t>(j - 1)];
      }
      candidates_[static_cast<std::size_t>(j)] = Candidate{lower_bound2, slot, voxel};
    }
  }
  int Size() const { return n_; }
  const Candidate& operator[](int i) const { return candidates_[static_cast<std::size_t>(i)]; }

 private:
  const LocalMap& map_;
  Eigen::Vector3i centre_;
  Eigen::Vector3i first_block_;
  std::array<const std::uint32_t*, 8> cells_{};
  std::array<bool, 8> loaded_{};
  std::array<Candidate, 26> candidates_;
  int n_ = 0;
};

void LocalMap::ScanVoxel(std::uint32_t slot, const Eigen::Vector3i& voxel, const Eigen::Vector3d& query_world,
                         Neighbours& best) const {
  const Eigen::Vector3d centre = VoxelCentre(voxel);
  const Eigen::Vector3f q = (query_world - centre).cast<float>();
  const float* p = Offsets(slot);
  const int count = counts_[slot];
  for (int j = 0; j < count; ++j, p += 3) {
    const float dx = p[0] - q.x(), dy = p[1] - q.y(), dz = p[2] - q.z();
    const float d2 = dx * dx + dy * dy + dz * dz;
    if (best.Accepts(d2)) best.Offer({d2, centre + Eigen::Vector3d(p[0], p[1], p[2])});
  }
}

void LocalMap::ScanRing1(const Ring1& ring1, const Eigen::Vector3d& query_world, Neighbours& best) const {
  for (int i = 0; i < ring1.Size(); ++i) {
    if (!best.MayContain(ring1[i].lower_bound2)) break;  // sorted: the rest are farther still
    ScanVoxel(ring1[i].slot, ring1[i].voxel, query_world, best);
  }
}

void LocalMap::ScanShell(int ring, const Eigen::Vector3i& centre, const Eigen::Vector3d& query_world,
                         const Eigen::Vector3d& local, Neighbours& best) const {
  // Consecutive voxels of the walk mostly share a block: remember the last one probed.
  Eigen::Vector3i last_block(VoxelHashIndex::kMaxCoordinate, 0, 0);  // no voxel's block
  const std::uint32_t* last_cells = nullptr;
  const auto visit = [&](int dx, int dy, int dz) {
    const Eigen::Vector3i offset(dx, dy, dz);
    if (!best.MayContain(LowerBound2(offset, local, params_.voxel_size_m))) return;
    const Eigen::Vector3i voxel = centre + offset;
    if (!VoxelBlockIndex::InRange(voxel)) return;
    const Eigen::Vector3i block = VoxelBlockIndex::BlockOf(voxel);
    if (block != last_block) {
      last_block = block;
      last_cells = index_.Block(block);
    }
    if (last_cells == nullptr) return;
    const std::uint32_t slot = last_cells[VoxelBlockIndex::CellOf(voxel)];
    if (slot != VoxelBlockIndex::kNotFound) ScanVoxel(slot, voxel, query_world, best);
  };
  for (int dx = -ring; dx <= ring; ++dx) {
    for (int dy = -ring; dy <= ring; ++dy) {
      // Inside the shell's x-y square only the two z caps belong to this ring.
      const int step_z = (std::abs(dx) == ring || std::abs(dy) == ring) ? 1 : 2 * ring;
      for (int dz = -ring; dz <= ring; dz += step_z) visit(dx, dy, dz);
    }
  }
}

void LocalMap::ScanAllVoxels(const Eigen::Vector3d& query_world, Neighbours& best) const {
  const double v = params_.voxel_size_m;
  for (std::size_t slot = 0; slot < voxels_.size(); ++slot) {
    if (counts_[slot] == 0) continue;
    const Eigen::Vector3i& voxel = voxel_of_slot_[slot];
    const Eigen::Vector3d lo = voxel.cast<double>() * v;
    const Eigen::Vector3d gap =
        (lo - query_world).cwiseMax(query_world - lo - Eigen::Vector3d::Constant(v)).cwiseMax(0.0);
    if (best.MayContain(gap.squaredNorm()))
      ScanVoxel(static_cast<std::uint32_t>(slot), voxel, query_world, best);
  }
}

int LocalMap::Search(const Eigen::Vector3d& query_world, double max_distance_m, Neighbours& best) const {
  if (best.Capacity() == 0 || num_points_ == 0 || !query_world.allFinite() || !(max_distance_m >= 0.0))
    return 0;
  const double v = params_.voxel_size_m;
  const Eigen::Vector3i centre = VoxelIndexOf(query_world);
  if (!VoxelBlockIndex::InRange(centre - Eigen::Vector3i::Ones()) ||
      !VoxelBlockIndex::InRange(centre + Eigen::Vector3i::Ones())) {
    ScanAllVoxels(query_world, best);  // at the edge of the coordinate range (~524 km out): no rings
    return best.Size();
  }
  const Eigen::Vector3d local = query_world - centre.cast<double>() * v;
  // Distance from the query to its own voxel's nearest face: after ring r every unvisited point is at
  // least r * v + border away.
  const double border = std::max(0.0, std::min(local.minCoeff(), v - local.maxCoeff()));
  const auto done = [&](int ring) {
    const double covered = ring * v + border;
    return covered > max_distance_m ||
           (best.Full() && best[best.Size() - 1].squared_distance <= covered * covered);
  };
  Ring1 ring1(*this, centre);
  const std::uint32_t own = ring1.Find(centre);
  if (own != VoxelBlockIndex::kNotFound) ScanVoxel(own, centre, query_world, best);
  if (done(0)) return best.Size();
  ring1.Collect(local, best);  // pruned by the k-th distance the own voxel gave
  ScanRing1(ring1, query_world, best);
  for (int ring = 2; !done(ring - 1); ++ring) {
    const std::size_t side = 2 * static_cast<std::size_t>(ring) + 1;
    if (side * side * side > 2 * NumVoxels()) {
      // The rings would visit more voxels than the map has: one pass over all of them is cheaper.
      best.Reset();
      ScanAllVoxels(query_world, best);
      break;
    }
    ScanShell(ring, centre, query_world, local, best);
  }
  return best.Size();
}

int LocalMap::SortedResult(const Eigen::Vector3d& query_world, double max_distance_m, const Neighbours& best,
                           std::vector<Eigen::Vector3d>& out, std::vector<double>* squared_distances) const {
  // Re-measured in double; the float ranking can differ from it only for near-ties (~1e-7 m^2).
  struct Item {
    double squared_distance;
    Eigen::Vector3d point;
  };
  std::array<Item, 64> inline_items;  // left uninitialised: only the first n are written and read
  std::vector<Item> heap_items;
  Item* items = inline_items.data();
  if (best.Size() > static_cast<int>(inline_items.size())) {
    heap_items.resize(static_cast<std::size_t>(best.Size()));
    items = heap_items.data();
  }
  const double max2 = max_distance_m * max_distance_m;
  int n = 0;
  for (int i = 0; i < best.Size(); ++i) {
    const Eigen::Vector3d& p = best[i].point_world;
    const double d2 = (p - query_world).squaredNorm();
    if (d2 <= max2) items[n++] = {d2, p};
  }
  for (int i = 1; i < n; ++i) {  // stable insertion sort: n is small and the input nearly sorted
    const Item item = items[i];
    int j = i;
    for (; j > 0 && items[j - 1].squared_distance > item.squared_distance; --j) items[j] = items[j - 1];
    items[j] = item;
  }
  out.resize(static_cast<std::size_t>(n));
  if (squared_distances != nullptr) squared_distances->resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    out[static_cast<std::size_t>(i)] = items[i].point;
    if (squared_distances != nullptr)
      (*squared_distances)[static_cast<std::size_t>(i)] = items[i].squared_distance;
  }
  return n;
}

int LocalMap::KNearest(const Eigen::Vector3d& query_world, int k, double max_distance_m,
                       std::vector<Eigen::Vector3d>& out, std::vector<double>* squared_distances) const {
  Neighbours best(k, max_distance_m);
  Search(query_world, max_distance_m, best);
  return SortedResult(query_world, max_distance_m, best, out, squared_distances);
}

namespace {

// Middle scatter eigenvalue below ratio x the largest: the points lie along a line (LocalMapParams).
bool IsLineLike(const Eigen::Vector3d* points, int n, double ratio) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) mean += points[i];
  mean /= n;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) scatter.noalias() += (points[i] - mean) * (points[i] - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter, Eigen::EigenvaluesOnly);  // ascending
  return eig.eigenvalues()[1] < ratio * eig.eigenvalues()[2];
}

}  // namespace

PlaneFit LocalMap::FitPlane(const Eigen::Vector3d& query_world, double plane_threshold_m) const {
  PlaneFit fit;
  Neighbours best(params_.knn, params_.max_neighbour_distance_m);
  Search(query_world, params_.max_neighbour_distance_m, best);
  std::array<Eigen::Vector3d, 64> points;
  const double max2 = params_.max_neighbour_distance_m * params_.max_neighbour_distance_m;
  for (int i = 0; i < best.Size(); ++i) {
    const Eigen::Vector3d& p = best[i].point_world;
    if ((p - query_world).squaredNorm() <= max2) points[static_cast<std::size_t>(fit.num_points++)] = p;
  }
  if (fit.num_points < params_.knn) return fit;

  // FAST-LIO2 esti_plane: min |A n' + 1|^2 over the neighbours (rows of A), via the normal equations.
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (int i = 0; i < fit.num_points; ++i) {
    const Eigen::Vector3d& p = points[static_cast<std::size_t>(i)];
    AtA.noalias() += p * p.transpose();
    Atb -= p;
  }
  const Eigen::Vector3d n_scaled = AtA.ldlt().solve(Atb);
  const double norm = n_scaled.norm();
  if (!std::isfinite(norm) || norm <= 0.0) return fit;
  fit.normal_world = n_scaled / norm;
  fit.offset = 1.0 / norm;
  for (int i = 0; i < fit.num_points; ++i) {
    const double r = std::abs(fit.normal_world.dot(points[static_cast<std::size_t>(i)]) + fit.offset);
    fit.max_abs_residual_m = std::max(fit.max_abs_residual_m, r);
  }
  fit.valid = fit.max_abs_residual_m <= plane_threshold_m;
  if (fit.valid && params_.min_plane_spread_ratio > 0.0) {
    fit.valid = !IsLineLike(points.data(), fit.num_points, params_.min_plane_spread_ratio);
  }
  return fit;
}

std::vector<PlaneFit> LocalMap::FitPlanes(const std::vector<Eigen::Vector3d>& queries_world,
                                          double plane_threshold_m) const {
  // Each fit depends only on its query, so the threads change speed, not results. (Visiting the queries
  // in Morton order instead of scan order was measured in bench_map and gained nothing.)
  std::vector<PlaneFit> fits(queries_world.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries_world.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i < r.end(); ++i) {
                        fits[i] = FitPlane(queries_world[i], plane_threshold_m);
                      }
                    });
  return fits;
}

}  // namespace pgff

#include "scan_knn.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "surprise_internal.h"

namespace pgff::surprise_internal {

namespace {

using Ranked = std::pair<double, std::uint32_t>;  // (squared distance, point index): the ranking

// The scan's points grouped by cell (counting sort on the cell's slot), coordinates copied next to each
// other so that a window of cells is a few contiguous runs.
struct CellTable {
  VoxelSlots cells;
  std::vector<std::uint32_t> begin;  // by slot, one more at the end: the slot's run in order / xyz
  std::vector<std::uint32_t> order;  // point indices, by slot, ascending within a slot
  std::vector<Eigen::Vector3d> xyz;  // points[order[j]]
};

CellTable MakeCellTable(const std::vector<Eigen::Vector3d>& points, double cell_m) {
  CellTable t;
  std::vector<std::uint32_t> slot_of(points.size(), VoxelBlockIndex::kNotFound);
  std::vector<std::uint32_t> count;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const Eigen::Vector3d scaled = (points[i] / cell_m).array().floor();
    if (scaled.cwiseAbs().maxCoeff() > 1e9) continue;  // no int cast out of range
    const Eigen::Vector3i cell = scaled.cast<int>();
    if (!VoxelBlockIndex::InRange(cell - Eigen::Vector3i::Ones()) ||
        !VoxelBlockIndex::InRange(cell + Eigen::Vector3i::Ones()))
      continue;
    slot_of[i] = t.cells.SlotOf(cell);
    if (slot_of[i] == count.size()) count.push_back(0);
    ++count[slot_of[i]];
  }
  t.begin.assign(count.size() + 1, 0);
  for (std::size_t s = 0; s < count.size(); ++s) t.begin[s + 1] = t.begin[s] + count[s];
  t.order.resize(t.begin.back());
  t.xyz.resize(t.begin.back());
  std::vector<std::uint32_t> next(t.begin.begin(), t.begin.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (slot_of[i] == VoxelBlockIndex::kNotFound) continue;
    const std::uint32_t j = next[slot_of[i]]++;
    t.order[j] = static_cast<std::uint32_t>(i);
    t.xyz[j] = points[i];
  }
  return t;
}

// The points of a window of cells, copied next to each other (x, y, z apart: the distance pass vectorises).
struct Window {
  std::vector<double> x, y, z;
  std::vector<std::uint32_t> index;

  void Clear() { x.clear(), y.clear(), z.clear(), index.clear(); }
  // The occupied cells within R of the centre on every axis, block by block (a hash probe per block).
  void AddCells(const CellTable& t, const Eigen::Vector3i& centre, int R) {
    using B = VoxelBlockIndex;
    const Eigen::Vector3i lo = centre.array() - R, hi = centre.array() + R;
    const Eigen::Vector3i block_lo = B::BlockOf(lo), block_hi = B::BlockOf(hi);
    for (int bx = block_lo.x(); bx <= block_hi.x(); ++bx) {
      for (int by = block_lo.y(); by <= block_hi.y(); ++by) {
        for (int bz = block_lo.z(); bz <= block_hi.z(); ++bz) {
          const Eigen::Vector3i block(bx, by, bz);
          if (!B::InRange(block * B::kBlockSide)) continue;
          const BlockCells cells = BlockCellsOf(t.cells.index, block);
          for (std::uint64_t bits = cells.occupied; bits != 0; bits &= bits - 1) {
            const int c = __builtin_ctzll(bits);
            const Eigen::Vector3i v = block * B::kBlockSide + Eigen::Vector3i(c & 3, (c >> 2) & 3, c >> 4);
            if ((v.array() >= lo.array()).all() && (v.array() <= hi.array()).all())
              AddCell(t, cells.cells[c]);
          }
        }
      }
    }
  }
  void AddCell(const CellTable& t, std::uint32_t slot) {
    if (slot == VoxelBlockIndex::kNotFound) return;
    for (std::uint32_t j = t.begin[slot]; j < t.begin[slot + 1]; ++j) {
      x.push_back(t.xyz[j].x()), y.push_back(t.xyz[j].y()), z.push_back(t.xyz[j].z());
      index.push_back(t.order[j]);
    }
  }
};

// Reused per thread (what it held before does not affect a result): one query's k nearest among a window.
struct Selection {
  static constexpr int kBuckets = 64;
  std::vector<double> d2;
  std::vector<std::uint8_t> bucket;
  std::vector<Ranked> kept;
  std::vector<std::uint32_t> selected;

  // The k nearest within the radius (squared: max2) of q among the window's points, nearest first, into
  // selected; returns the squared distance of the last one kept. The candidates are counted in buckets of
  // equal d^2 width (a point on a surface has about as many neighbours in each); bucket(d^2) is monotone,
  // so the first buckets that hold k candidates hold the k nearest, and only those are sorted.
  double Select(const Window& w, const Eigen::Vector3d& q, int k, double max2) {
    const std::size_t n = w.index.size();
    d2.resize(n);
    bucket.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = w.x[j] - q.x(), dy = w.y[j] - q.y(), dz = w.z[j] - q.z();
      d2[j] = dx * dx + dy * dy + dz * dz;  // the same sum as (p - q).squaredNorm()
    }
    const double scale = max2 > 0.0 ? kBuckets / max2 : 0.0;
    std::array<int, kBuckets + 1> count{};  // [kBuckets]: beyond the radius
    for (std::size_t j = 0; j < n; ++j) {
      const int b = d2[j] <= max2 ? std::min(kBuckets - 1, static_cast<int>(d2[j] * scale)) : kBuckets;
      bucket[j] = static_cast<std::uint8_t>(b);
      ++count[static_cast<std::size_t>(b)];
    }
    int last = 0;
    for (int total = 0; last < kBuckets - 1; ++last) {
      total += count[static_cast<std::size_t>(last)];
      if (total >= k) break;
    }
    kept.clear();
    for (std::size_t j = 0; j < n; ++j) {
      if (bucket[j] <= last) kept.emplace_back(d2[j], w.index[j]);
    }
    std::sort(kept.begin(), kept.end());
    kept.resize(std::min(kept.size(), static_cast<std::size_t>(k)));
    selected.resize(kept.size());
    for (std::size_t m = 0; m < kept.size(); ++m) selected[m] = kept[m].second;
    return kept.empty() ? 0.0 : kept.back().first;
  }
};

struct Workspace {
  std::vector<Window> windows;  // [R - 1]: the cells within R of the centre cell on every axis
  Selection selection;
};

}  // namespace

void ForEachScanNeighbourhood(const std::vector<Eigen::Vector3d>& points, int k, double radius_m,
                              double cell_m,
                              const std::function<void(std::size_t, const ScanNeighbourList&)>& f) {
  const CellTable t = MakeCellTable(points, cell_m);
  const double max2 = radius_m * radius_m;
  // Beyond `reach` cells on some axis a point is farther than the radius from any query of the centre cell.
  const int reach = static_cast<int>(std::floor(radius_m / cell_m)) + 1;
  ForEachSlotByBlock(t.cells, [&](std::uint32_t slot, const NeighbourBlocks& near) {
    thread_local Workspace w;
    w.windows.resize(static_cast<std::size_t>(reach));
    const Eigen::Vector3i cell = t.cells.voxels[slot];
    Window& window1 = w.windows[0];
    window1.Clear();
    window1.AddCell(t, slot);  // the own cell first
    for (int n = 0; n < 27; ++n) {
      if (n != 13) window1.AddCell(t, near.Find(cell + NeighbourOffset(n)));
    }
    int built = 1;  // windows built for this cell
    const Eigen::Vector3d lo = cell.cast<double>() * cell_m;
    for (std::uint32_t j = t.begin[slot]; j < t.begin[slot + 1]; ++j) {
      const Eigen::Vector3d& q = t.xyz[j];
      const Eigen::Vector3d local = q - lo;
      // Every point outside window R is at least R cell_m + border from q (less a rounding margin).
      const double border = std::max(0.0, std::min(local.minCoeff(), cell_m - local.maxCoeff())) -
                            1e-9 * (1.0 + q.cwiseAbs().maxCoeff());
      for (int R = 1;; ++R) {
        Window& window = w.windows[static_cast<std::size_t>(R - 1)];
        if (R > built) {  // built once per cell, when a query first needs it
          window.Clear();
          window.AddCells(t, cell, R);
          built = R;
        }
        const double last2 = w.selection.Select(window, q, k, max2);
        const double covered = std::max(0.0, R * cell_m + border);
        const bool full = static_cast<int>(w.selection.selected.size()) == k;
        if (R == reach || (full ? last2 : max2) < covered * covered) break;
      }
      f(t.order[j],
        ScanNeighbourList{w.selection.selected.data(), static_cast<int>(w.selection.selected.size())});
    }
  });
}

}  // namespace pgff::surprise_internal

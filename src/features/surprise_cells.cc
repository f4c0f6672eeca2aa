#include <Eigen/Eigenvalues>

#include "surprise_internal.h"

namespace pgff::surprise_internal {

// The eigenvalue descriptor (eqs 4-6) of a covariance.
Descriptor DescriptorOfCovariance(const Eigen::Matrix3d& C, double epsilon, Eigen::Vector3d* normal) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(C, normal != nullptr ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (normal != nullptr) *normal = eig.eigenvectors().col(0);
  const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);  // ascending
  return DescriptorFromEigenvalues(l[2], l[1], l[0], epsilon);
}

// neighbourhood = cells: per cell the count, sum and sum of outer products of its points' offsets from
// the cell centre; a point's neighbourhood is the 27 cells around its own, combined about its own cell's
// centre (offsets stay small: no cancellation far from the origin). Points of one cell share it.
std::vector<Descriptor> CellDescriptors(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p,
                                        std::vector<std::uint8_t>& isolated, std::vector<Eigen::Vector3d>* normals) {
  struct Moments {
    int n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  };
  const double c = p.cell_size_m;
  VoxelSlots cells;
  std::vector<Moments> moments;
  std::vector<std::uint32_t> slot_of(points.size(), VoxelBlockIndex::kNotFound);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i cell = VoxelOf(points[i], c);
    if (!points[i].allFinite() || !VoxelBlockIndex::InRange(cell - Eigen::Vector3i::Ones()) ||
        !VoxelBlockIndex::InRange(cell + Eigen::Vector3i::Ones())) {
      continue;
    }
    const std::uint32_t slot = cells.SlotOf(cell);
    if (slot == moments.size()) moments.emplace_back();
    const Eigen::Vector3d d = points[i] - (cell.cast<double>().array() + 0.5).matrix() * c;
    Moments& m = moments[slot];
    ++m.n;
    m.sum += d;
    m.outer.noalias() += d * d.transpose();
    slot_of[i] = slot;
  }
  std::vector<Descriptor> descriptor_of_slot(cells.voxels.size());
  std::vector<Eigen::Vector3d> normal_of_slot(normals != nullptr ? cells.voxels.size() : 0, Eigen::Vector3d::Zero());
  std::vector<std::uint8_t> isolated_slot(cells.voxels.size(), 0);
  ForEachSlotByBlock(cells, [&](std::uint32_t slot, const NeighbourBlocks& near) {
    int n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t j = near.Find(cells.voxels[slot] + Eigen::Vector3i(dx, dy, dz));
          if (j == VoxelBlockIndex::kNotFound) continue;
          const Moments& m = moments[j];
          const Eigen::Vector3d shift = Eigen::Vector3d(dx, dy, dz) * c;  // cell j's centre - own centre
          n += m.n;
          sum += m.sum + m.n * shift;
          outer += m.outer + m.sum * shift.transpose() + shift * m.sum.transpose() +
                   m.n * shift * shift.transpose();
        }
      }
    }
    if (n < 3) {
      isolated_slot[slot] = 1;
      descriptor_of_slot[slot] = Descriptor(0.0, 0.0, 1.0);
      return;
    }
    const Eigen::Vector3d mean = sum / n;
    descriptor_of_slot[slot] = DescriptorOfCovariance(outer / n - mean * mean.transpose(), p.epsilon,
                                                      normals != nullptr ? &normal_of_slot[slot] : nullptr);  // eq 3
  });
  std::vector<Descriptor> out(points.size(), Descriptor(0.0, 0.0, 1.0));
  if (normals != nullptr) normals->assign(points.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (slot_of[i] == VoxelBlockIndex::kNotFound || isolated_slot[slot_of[i]]) {
      isolated[i] = 1;
      continue;
    }
    out[i] = descriptor_of_slot[slot_of[i]];
    if (normals != nullptr) (*normals)[i] = normal_of_slot[slot_of[i]];
  }
  return out;
}

}  // namespace pgff::surprise_internal

// PGFF feature weighting (Algorithm 1): geometric surprise S_i (eqs 3-10), particle consensus C_i over
// the points lazy evaluation selects (eqs 11-17), combined w_i = (1 + alpha_S S_i) C_i^beta (eq 19).
//
// Lazy evaluation (sec 3.6.2: "approximately 30% of points"): the particles evaluate the lazy_fraction of
// points with the highest S that also have S > s_min. Points it skips get C = the mean C of the evaluated
// points (skipped_consensus = mean; they are the redundant planar points, neither trusted more nor less
// than the frame's typical point) or C = 1 (skipped_consensus = one).
// Ablations (Table 7): no-surprise: S = 0 for every point, the particles evaluate an evenly strided subset of
// the same size; no-particles: C = 1; no-coupling: fixed M and a fixed jitter covariance.
// Degeneracy (issue 22, DegeneracyParams): with mode = project, the weighting also gives the update the
// map T of degeneracy.h, built from the scan's eq-3 normals weighted by the final w; mode = off is the
// paper's literal weighting.
#pragma once

#include <memory>

#include "pgff/features/consensus.h"
#include "pgff/features/params.h"
#include "pgff/features/point_weighting.h"
#include "pgff/features/surprise.h"
#include "pgff/features/surprise_map.h"

namespace pgff {

class PgffWeighting : public PointWeighting {
 public:
  PgffWeighting(const SurpriseParams& surprise, const ConsensusParams& consensus, std::uint64_t seed,
                const DegeneracyParams& degeneracy = DegeneracyParams{});

  std::vector<double> Compute(const std::vector<Eigen::Vector3d>& points_imu, const NavState& prior,
                              const state::Cov& P_prior, const LocalMap& map,
                              WeightingDiagnostics& diag) override;
  const PointWeights& LastWeights() const override { return last_; }
  const InformationMap* LastInformationMap() const override {
    return degeneracy_params_.mode == DegeneracyMode::kProject ? &last_map_.T : nullptr;
  }
  const DegeneracyMap& LastDegeneracyMap() const { return last_map_; }
  /// The last frame's surprise (S, descriptors, normals and the point counts of SurpriseResult).
  const SurpriseResult& LastSurprise() const { return last_surprise_; }
  /// neighbourhood = map: what the cache did in the last frame.
  const MapSurpriseStats& LastMapSurpriseStats() const { return map_surprise_.LastStats(); }

  /// The lazy-evaluation mask for surprise values S (see the header comment).
  std::vector<bool> LazyMask(const std::vector<double>& surprise) const;

 private:
  SurpriseParams surprise_params_;
  ConsensusParams consensus_params_;
  DegeneracyParams degeneracy_params_;
  DegeneracyMap last_map_;
  ParticleConsensus consensus_;
  MapSurprise map_surprise_;  // neighbourhood = map: the descriptor cache, kept across frames
  SurpriseResult last_surprise_;
  PointWeights last_;
};

}  // namespace pgff

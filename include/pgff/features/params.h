// PGFF feature weighting parameters: paper Table 1 values where it gives them. Values the paper leaves
// open (DESIGN.md section 6) carry a provisional default here and are decided, with the reason written
// next to the code that uses them, in the PGFF weighting module.
#pragma once

#include <span>

#include "pgff/common/params.h"

namespace pgff {

/// Where the local covariance of eq 3 comes from (SurpriseParams::neighbourhood).
enum class SurpriseNeighbourhood { kKnn, kCells, kMap };
inline constexpr EnumSpelling<SurpriseNeighbourhood> kSurpriseNeighbourhoodSpellings[] = {
    {SurpriseNeighbourhood::kKnn, "knn"},
    {SurpriseNeighbourhood::kCells, "cells"},
    {SurpriseNeighbourhood::kMap, "map"},
};
constexpr auto Spellings(SurpriseNeighbourhood) {
  return std::span(kSurpriseNeighbourhoodSpellings);
}

/// The consensus C of points lazy evaluation skips.
enum class SkippedConsensus { kMean, kOne };
inline constexpr EnumSpelling<SkippedConsensus> kSkippedConsensusSpellings[] = {
    {SkippedConsensus::kMean, "mean"},
    {SkippedConsensus::kOne, "one"},
};
constexpr auto Spellings(SkippedConsensus) {
  return std::span(kSkippedConsensusSpellings);
}

/// The ablations of paper Table 7.
enum class ConsensusAblation { kNone, kNoSurprise, kNoParticles, kNoCoupling };
inline constexpr EnumSpelling<ConsensusAblation> kConsensusAblationSpellings[] = {
    {ConsensusAblation::kNone, "none"},
    {ConsensusAblation::kNoSurprise, "no-surprise"},
    {ConsensusAblation::kNoParticles, "no-particles"},
    {ConsensusAblation::kNoCoupling, "no-coupling"},
};
constexpr auto Spellings(ConsensusAblation) {
  return std::span(kConsensusAblationSpellings);
}

/// How the weighting treats directions the scan's geometry does not constrain (DegeneracyParams::mode).
enum class DegeneracyMode { kOff, kProject };
inline constexpr EnumSpelling<DegeneracyMode> kDegeneracyModeSpellings[] = {
    {DegeneracyMode::kOff, "off"},
    {DegeneracyMode::kProject, "project"},
};
constexpr auto Spellings(DegeneracyMode) {
  return std::span(kDegeneracyModeSpellings);
}

/// Geometric surprise prior, section 3.2 (eqs 3-10).
struct SurpriseParams {
  int k = 20;                       ///< Table 1: neighbourhood size for the covariance (eq 3)
  double voxel_size_m = 0.5;        ///< Table 1: delta_v, voxel resolution of the statistics (eq 8)
  int region_radius_voxels = 3;     ///< Table 1: r_v, regional radius (eq 9)
  double alpha_s = 2.0;             ///< Table 1: alpha_S, surprise influence (eq 10)
  double sigma_r_voxels = 1.5;      ///< eq 9 smoothing (open in the paper; provisional: r_v / 2)
  double epsilon = 1e-6;            ///< stability constant of eqs 4-7
  double neighbour_radius_m = 2.0;  ///< k-NN search radius (fewer than 3 neighbours: S = 0)
  /// map | knn | cells. map (the default; sec 3.6.2's cached descriptors, include/pgff/features/
  /// surprise_map.h): the covariance of the odometry map's points in the 3 x 3 x 3 map voxels around the
  /// point's voxel at the prior pose, from the voxels' moments, with descriptors, eq-9 means and S cached per
  /// map block across frames. Needs region_radius_voxels < 4; delta_v is the map's voxel size. knn is eq 3
  /// read literally: the exact k nearest scan points of every scan point (about 0.7 us per point on HDL-64E
  /// scans; examples/config/paper-literal.yaml). cells (a pgff speed option) takes the covariance of the scan
  /// points in the 3 x 3 x 3 cells of cell_size_m around the point's cell from per-cell moments.
  /// Why map is the default (docs/RESULTS.md, "Issue 22: the cached descriptors become the default"): the
  /// paper computes its descriptors this way too (cached in the map, updated as points are added), and the
  /// weighting costs 1.4 / 2.6 ms instead of 5.5 / 12 ms per HDL-32E / HDL-64E frame; the ATE is even on
  /// the training sequences and 2 % higher on average on five held-out ones.
  SurpriseNeighbourhood neighbourhood = SurpriseNeighbourhood::kMap;
  double cell_size_m = 0.5;  ///< cells mode: the cell edge (m)
  /// map mode: a block's cached values are recomputed when the point count of the 27 map blocks around it
  /// moved by more than this share since they were computed (0: on any change, exact; surprise_map.h).
  /// 0.25: on the HDL-64E walk ~950 descriptors recomputed per frame against ~1950 at 0.1 (weights
  /// 3.5 against 4.5 ms with correspondence_at_prior, single runs); ATE on the seed-2 sequences 11.78 /
  /// 11.40 mm against 11.88 / 11.37 at 0.1 and 12.25 / 11.48 exact (docs/RESULTS.md, third round).
  double map_refresh_ratio = 0.25;

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("k", k, "points", "k-NN size of the local covariance (eq 3)");
    v("voxel_size_m", voxel_size_m, "m", "delta_v: voxel size of the descriptor statistics (eq 8)");
    v("region_radius_voxels", region_radius_voxels, "voxels", "r_v: regional radius (eq 9)");
    v("alpha_s", alpha_s, "", "alpha_S: surprise influence, w_S = 1 + alpha_S S (eq 10)");
    v("sigma_r_voxels", sigma_r_voxels, "voxels", "sigma_r: Gaussian smoothing of eq 9");
    v("epsilon", epsilon, "", "stability constant of eqs 4-7");
    v("neighbour_radius_m", neighbour_radius_m, "m", "k-NN search radius of the covariance");
    v("neighbourhood", neighbourhood, "",
      "map (3x3x3 map voxels, cached: fastest) | knn (eq 3 literally) | cells (3x3x3 scan cells)");
    v("cell_size_m", cell_size_m, "m", "cells neighbourhood: cell edge");
    v("map_refresh_ratio", map_refresh_ratio, "",
      "map neighbourhood: recompute a block's cache when its map surroundings grew by this share (0: exact)");
  }
};

/// Particle consensus, section 3.3 (eqs 11-17) and 3.6.2 (lazy evaluation, adaptive M).
struct ConsensusParams {
  int num_particles = 50;      ///< Table 1: M (base particle count)
  double tau_c_m = 0.3;        ///< Table 1: tau_c, correspondence threshold (eq 12)
  double beta = 2.0;           ///< Table 1: consensus sharpness, w_C = C^beta (eq 15)
  double gamma = 0.5;          ///< Table 1: resample when N_eff < gamma M (eq 16)
  double sigma_d_m = 0.1;      ///< eq 14 likelihood scale (open; provisional)
  double s_min = 0.05;         ///< lazy evaluation threshold on S_i (open; provisional)
  double eta = 0.1;            ///< jitter scale of eq 17 (open; provisional)
  int m_min = 50;              ///< adaptive M = m_min + floor(kappa tr(Sigma)) (open; provisional)
  int m_max = 100;             ///< upper bound of adaptive M (open; provisional)
  double kappa = 1000.0;       ///< particles per unit trace of the pose covariance (open; provisional)
  bool adaptive_count = true;  ///< false fixes M = num_particles (ablation w/o coupling)
  double lazy_fraction = 0.3;  ///< share of points (highest S) evaluated by the particles (sec 3.6.2)
  SkippedConsensus skipped_consensus = SkippedConsensus::kMean;  ///< mean | one: C of skipped points
  /// When the particles agree on (almost) nothing - the prior is far broader than tau_c, as on the first
  /// motion of LiDAR-only mode - eq 19 would give every point w ~ 0 and the update no information. Below
  /// this mean consensus (over the evaluated points) the frame uses C = 1 (surprise-only weights) and its
  /// frames.csv note says "consensus fallback". Not in the paper, whose IMU prior is always narrow.
  double min_frame_consensus = 0.05;
  /// none | no-surprise | no-particles | no-coupling (Table 7)
  ConsensusAblation ablation = ConsensusAblation::kNone;
  double fixed_jitter_rot_rad = 0.005;  ///< no-coupling ablation: jitter std that ignores Sigma
  double fixed_jitter_pos_m = 0.02;
  /// d(T_m p, M) of eq 12 from the planes met at the prior pose (own voxel and face neighbours, looked
  /// up once per point), unless particle m moves the point to another voxel. The same distances as the
  /// search per particle and point (false, the literal path), with M times fewer hash probes: the
  /// particles lie millimetres from the prior, inside the point's voxel (issue 22).
  bool reuse_prior_planes = true;
  /// Consensus as agreement on one correspondence (the default; false is the paper's search per particle,
  /// examples/config/paper-literal.yaml): each evaluated point's plane is searched once, at the prior pose,
  /// and every particle's d(T_m p, M) of eq 12 is its distance to that plane, as a point-to-plane update
  /// would use it: one plane distance per particle and point (issue 22). A particle keeps the prior's
  /// plane only while a bound on its displacement of the point stays below one map voxel; past that it
  /// searches as the literal path does, so aliasing along a row of identical structures still shows when
  /// the prior is wide (an IMU prior never gets there). With the point in its prior voxel it equals the
  /// search whenever the voxel has its own plane (the faces otherwise are taken in the prior's order).
  bool correspondence_at_prior = true;
  /// With correspondence_at_prior: a point no particle can move out of its voxel nor across tau_c takes
  /// the vote all particles give it without a pass per particle, and those points' eq 14 cost is one
  /// quadratic form in the pose (consensus.cc, SettledPoints): the same votes, the cost to rounding. An
  /// IMU prior settles nearly every point (issue 22: 0.70 -> 0.25 ms on an HDL-64E frame). false votes
  /// every point per particle; it is there to check the shortcut.
  bool settle_votes = true;

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("num_particles", num_particles, "", "M: base particle count");
    v("tau_c_m", tau_c_m, "m", "tau_c: correspondence threshold (eq 12)");
    v("beta", beta, "", "beta: consensus sharpness (eq 15)");
    v("gamma", gamma, "", "gamma: resampling threshold on N_eff / M (eq 16)");
    v("sigma_d_m", sigma_d_m, "m", "sigma_d: particle likelihood scale (eq 14)");
    v("s_min", s_min, "", "S_min: lazy evaluation threshold on the surprise");
    v("eta", eta, "", "eta: jitter scale of the resampled particles (eq 17)");
    v("m_min", m_min, "", "M_min of the adaptive particle count");
    v("m_max", m_max, "", "M_max of the adaptive particle count");
    v("kappa", kappa, "1/(m^2 or rad^2)", "kappa of the adaptive particle count");
    v("adaptive_count", adaptive_count, "", "scale M with tr(Sigma) (false: fixed M)");
    v("lazy_fraction", lazy_fraction, "", "share of points (highest surprise) the particles evaluate");
    v("skipped_consensus", skipped_consensus, "", "mean|one: consensus of points lazy evaluation skips");
    v("min_frame_consensus", min_frame_consensus, "",
      "below this mean consensus a frame falls back to C = 1 (surprise-only weights)");
    v("ablation", ablation, "", "none|no-surprise|no-particles|no-coupling (paper Table 7)");
    v("fixed_jitter_rot_rad", fixed_jitter_rot_rad, "rad",
      "jitter std of the no-coupling ablation (rotation)");
    v("fixed_jitter_pos_m", fixed_jitter_pos_m, "m", "jitter std of the no-coupling ablation (position)");
    v("reuse_prior_planes", reuse_prior_planes, "",
      "particles reuse the planes met at the prior pose (same distances; false: a search per particle)");
    v("correspondence_at_prior", correspondence_at_prior, "",
      "every particle measures the plane met at the prior pose (one correspondence per point: faster)");
    v("settle_votes", settle_votes, "",
      "correspondence_at_prior: points no particle can move across tau_c vote once (false: per particle)");
  }
};

/// Degeneracy-aware information (issue 22; not in the paper, whose literal design is mode = off): the
/// scan's own planar normals (the k-NN covariances of eq 3) say which pose directions the geometry
/// constrains; in the directions it does not (a tunnel's axis, a field's x, y and yaw), the update's
/// point-to-plane information comes from map planes fitted to sparse, line-like neighbourhoods (grazing
/// floors and ceilings), whose tilted normals anchor the scan to the map (measured in the tunnel: those
/// planes gave the axis a third of the strongest direction's information where the walls give none).
/// `project` removes that share of the information, so that the IMU prior carries those
/// directions. Applied with an IMU only: in LiDAR-only mode LioOdometry ignores it (the motion model
/// cannot carry a direction through a stop). See include/pgff/features/degeneracy.h.
struct DegeneracyParams {
  DegeneracyMode mode = DegeneracyMode::kProject;  ///< off (the paper) | project
  /// rho: a direction whose geometric information lambda is below rho times the strongest direction's of
  /// its block (rotation or translation) scales the update's rows by s = lambda / (rho lambda_max), its
  /// information by s^2 (above rho: untouched). 0.02: what map planes tilted by 8 deg would give a
  /// direction the geometry leaves free.
  double weak_ratio = 0.02;
  /// Points whose scan neighbourhood has planarity a_2D (eq 5) below this give no normal to the count.
  double min_planarity = 0.5;

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("mode", mode, "", "off (the paper) | project: drop update information the scan geometry lacks");
    v("weak_ratio", weak_ratio, "", "rho: directions below rho x the strongest of their block are weak");
    v("min_planarity", min_planarity, "", "a_2D a point needs for its normal to count as geometry");
  }
};

}  // namespace pgff

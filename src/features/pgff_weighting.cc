#include "pgff/features/pgff_weighting.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pgff {

namespace {

// Eq 19, w = w_S C^beta, and the frame's S, C, w for figures (last) and frames.csv (diag).
std::vector<double> CombineWeights(const std::vector<double>& S, const std::vector<double>& w_S,
                                   const std::vector<double>& C, const std::vector<bool>& evaluated, double beta,
                                   PointWeights& last, WeightingDiagnostics& diag) {
  const std::size_t n = S.size();
  std::vector<double> w(n);
  last = PointWeights{};
  last.surprise.reserve(n), last.consensus.reserve(n), last.weight.reserve(n), last.evaluated.reserve(n);
  double sum_s = 0, sum_c = 0, sum_w = 0;
  // Most points share a C (the skipped points' mean, 0 or 1): pow once per run of equal C, the same bytes.
  double last_c = 1.0, last_pow = std::pow(1.0, beta);
  for (std::size_t i = 0; i < n; ++i) {
    if (C[i] != last_c) last_c = C[i], last_pow = std::pow(C[i], beta);
    w[i] = w_S[i] * last_pow;  // eq 19
    last.surprise.push_back(static_cast<float>(S[i]));
    last.consensus.push_back(static_cast<float>(C[i]));
    last.weight.push_back(static_cast<float>(w[i]));
    last.evaluated.push_back(evaluated[i]);
    sum_s += S[i], sum_c += C[i], sum_w += w[i];
  }
  if (n > 0) {
    diag.mean_surprise = sum_s / n;
    diag.mean_consensus = sum_c / n;
    diag.mean_weight = sum_w / n;
  }
  return w;
}

}  // namespace

PgffWeighting::PgffWeighting(const SurpriseParams& surprise, const ConsensusParams& consensus,
                             std::uint64_t seed, const DegeneracyParams& degeneracy)
    : surprise_params_(surprise),
      consensus_params_(consensus),
      degeneracy_params_(degeneracy),
      consensus_(consensus, seed),
      map_surprise_(surprise) {}

std::vector<bool> PgffWeighting::LazyMask(const std::vector<double>& surprise) const {
  const std::size_t n = surprise.size();
  const auto count = static_cast<std::size_t>(std::llround(consensus_params_.lazy_fraction * n));
  std::vector<bool> mask(n, false);
  if (consensus_params_.ablation == ConsensusAblation::kNoSurprise) {
    for (std::size_t k = 0; k < count; ++k) mask[k * n / count] = true;  // evenly strided, same share
    return mask;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  // The `count` highest S, ties by index (a strict total order, so the set is that of a stable sort by S):
  // a selection, not a sort (issue 22).
  const std::size_t top = std::min(count, n);
  const auto before = [&](std::size_t a, std::size_t b) {
    return surprise[a] > surprise[b] || (surprise[a] == surprise[b] && a < b);
  };
  if (top < n)
    std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(top), order.end(), before);
  for (std::size_t k = 0; k < top; ++k) {
    if (surprise[order[k]] > consensus_params_.s_min) mask[order[k]] = true;
  }
  return mask;
}

std::vector<double> PgffWeighting::Compute(const std::vector<Eigen::Vector3d>& points_imu,
                                           const NavState& prior, const state::Cov& P_prior,
                                           const LocalMap& map, WeightingDiagnostics& diag) {
  const std::size_t n = points_imu.size();
  const ConsensusAblation ablation = consensus_params_.ablation;
  std::vector<double> S(n, 0.0), w_S(n, 1.0);
  const bool degeneracy = degeneracy_params_.mode == DegeneracyMode::kProject;
  SurpriseResult& surprise = last_surprise_;
  surprise = SurpriseResult{};
  if (ablation != ConsensusAblation::kNoSurprise || degeneracy) {
    surprise = surprise_params_.neighbourhood == SurpriseNeighbourhood::kMap
                   ? map_surprise_.Compute(points_imu, prior.R_world_imu, prior.p_world_imu, map, degeneracy)
                   : ComputeSurprise(points_imu, surprise_params_, degeneracy);
  }
  if (ablation != ConsensusAblation::kNoSurprise) {
    S = surprise.surprise;
    w_S = surprise.weight;
  }
  std::vector<double> C(n, 1.0);
  std::vector<bool> evaluated(n, false);
  if (ablation != ConsensusAblation::kNoParticles) {
    evaluated = LazyMask(S);
    const PoseCovariance Sigma_pose = P_prior.topLeftCorner<6, 6>();  // the prior: causality (eq 2)
    const ConsensusResult cr = consensus_.Evaluate(points_imu, evaluated, prior, Sigma_pose, map);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += evaluated[i] ? cr.consensus[i] : 0.0;
    const double mean_evaluated = cr.evaluated > 0 ? sum / cr.evaluated : 1.0;
    const double skipped =
        consensus_params_.skipped_consensus == SkippedConsensus::kOne ? 1.0 : mean_evaluated;
    if (cr.evaluated > 0 && mean_evaluated < consensus_params_.min_frame_consensus) {
      diag.note = "consensus fallback";  // the particles say nothing this frame (ConsensusParams)
    } else {
      for (std::size_t i = 0; i < n; ++i) C[i] = evaluated[i] ? cr.consensus[i] : skipped;
    }
    diag.n_eff = cr.n_eff;
    diag.max_particle_weight = cr.max_weight;
    diag.resampled = cr.resampled;
    diag.num_particles = cr.num_particles;
    diag.share_evaluated = n > 0 ? static_cast<double>(cr.evaluated) / n : 0.0;
  }
  const std::vector<double> w = CombineWeights(S, w_S, C, evaluated, consensus_params_.beta, last_, diag);
  if (degeneracy) {
    last_map_ = MakeDegeneracyMap(
        ScanGeometricInformation(points_imu, surprise, w, prior.R_world_imu, degeneracy_params_),
        degeneracy_params_.weak_ratio);
    if (*diag.note == '\0' && last_map_.min_scale < 0.5) diag.note = "degenerate direction";
  }
  return w;
}

}  // namespace pgff

#include "pgff/features/consensus.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "pgff/lie/so3.h"

namespace pgff {

namespace {

struct Particle {
  Eigen::Matrix<double, 6, 1> delta;  ///< [dtheta, dp] from the prior
  Eigen::Matrix3d R_world_imu;
  Eigen::Vector3d p_world_imu;
};

Particle MakeParticle(const NavState& prior, const Eigen::Matrix<double, 6, 1>& delta) {
  return {delta, prior.R_world_imu * lie::ExpSO3(delta.head<3>()), prior.p_world_imu + delta.tail<3>()};
}

// DistanceToMap's search with the plane lookup given: plane_of(face, q) is the plane of the voxel holding
// q, face -1 for p_world's own voxel, else 2 * axis + side for the face neighbour q lies in (nullptr: none).
// found (if not null) receives the plane the distance is to (nullptr: none).
template <class PlaneOf>
double SearchFaces(const Eigen::Vector3d& p_world, const Eigen::Vector3d& floor_of_p, double voxel_m,
                   double max_m, PlaneOf&& plane_of, const VoxelPlane** found = nullptr) {
  if (found != nullptr) *found = nullptr;
  if (const VoxelPlane* plane = plane_of(-1, p_world)) {
    if (found != nullptr) *found = plane;
    return std::abs(plane->SignedDistance(p_world));
  }
  // A point on a surface can fall just across a voxel face: try the face neighbours, nearest face first,
  // as long as the face is nearer than max_m (farther, the point cannot be within max_m of a plane there).
  const Eigen::Vector3d f = p_world / voxel_m - floor_of_p;  // in [0, 1)^3
  std::array<std::pair<double, int>, 6> faces;               // (distance to the face in m, 2 * axis + side)
  for (int a = 0; a < 3; ++a) {
    faces[2 * a] = {f[a] * voxel_m, 2 * a};
    faces[2 * a + 1] = {(1.0 - f[a]) * voxel_m, 2 * a + 1};
  }
  std::sort(faces.begin(), faces.end());
  for (const auto& [distance_m, face] : faces) {
    if (distance_m >= max_m) break;
    Eigen::Vector3d neighbour = p_world;
    neighbour[face / 2] += (face % 2 == 0 ? -1.0 : 1.0) * (distance_m + 0.5 * voxel_m);
    if (const VoxelPlane* plane = plane_of(face, neighbour)) {
      if (found != nullptr) *found = plane;
      return std::abs(plane->SignedDistance(p_world));
    }
  }
  return std::numeric_limits<double>::infinity();
}

// The planes a point can meet, looked up once at the prior pose (ConsensusParams::reuse_prior_planes):
// the particles lie within millimetres of the prior (the IMU prior is far narrower than a voxel), so
// nearly every particle puts the point in the same voxel, and its distance needs no hash probe. A
// particle that moves the point to another voxel takes DistanceToMap's own path: the result is the same.
struct PriorPlanes {
  struct Point {
    Eigen::Vector3i voxel;  ///< UsablePriorVoxel at the prior (set when usable)
    bool usable = false;
    std::array<std::int32_t, 7> plane{};  ///< into planes: own voxel, then face 2 * axis + side; -1 none
  };
  std::vector<Point> points;  ///< by evaluated point (Build)
  std::vector<VoxelPlane> planes;
  /// ConsensusParams::correspondence_at_prior: the plane each point's search meets at the prior pose
  /// (into planes, -1: none within tau_c), filled by FixCorrespondences instead of Build. planes holds
  /// only those, in point order, so this is also the point's row of fixed_terms.
  std::vector<std::int32_t> prior_plane;
  /// The distances to those planes as one affine function of the particle's pose per point: for point k
  /// on the plane (n, mean), n . (R p_k + t - mean) = <n p_k^T, R>_F + n . (t - t_ref) + n . (t_ref - mean),
  /// with t_ref the prior's position (small terms far from the world origin). Columns 0-8 hold n p_k^T
  /// (row-major), 9-11 n, 12 the constant, by row of the points with a plane (prior_plane, -1 for none):
  /// a distance without a transform or a plane lookup, and the settled points' cost as one quadratic
  /// form (SettledPoints; issue 22: the consensus's share of the frame). Filled by FixCorrespondences.
  Eigen::Matrix<double, Eigen::Dynamic, 13, Eigen::RowMajor> fixed_terms;
  Eigen::Vector3d t_ref = Eigen::Vector3d::Zero();
  /// A particle keeps point k's prior correspondence only while it moves the point by less than a voxel
  /// (a particle R = R_prior Exp(dtheta), t = t_prior + dt moves it by at most |dtheta| |p| + |dt|, with
  /// |p| = fixed_range_m): within a voxel the plane met at the prior is still the local surface. Beyond,
  /// it measures DistanceToMap's search, as without correspondence_at_prior: a particle that slides a
  /// point along a row of identical pillars into the next one votes on what it meets there. Points
  /// without a usable prior voxel always search (fixed_range_m = +inf). An IMU prior (millimetres,
  /// hundredths of a degree) never reaches a voxel, so this costs one comparison per particle and point.
  std::vector<double> fixed_range_m;
  double voxel_m = 0.0;

  void Build(const Particle& prior, const std::vector<Eigen::Vector3d>& points_imu,
             const std::vector<std::size_t>& idx, const LocalMap& map);
  void FixCorrespondences(const Particle& prior, const std::vector<Eigen::Vector3d>& points_imu,
                          const std::vector<std::size_t>& idx, const LocalMap& map, double max_m);
  double Distance(std::size_t k, const Eigen::Vector3d& p_world, const LocalMap& map, double max_m) const;
  /// The signed distance of each row's point to its plane at the prior pose (FixCorrespondences).
  std::vector<double> prior_distance;
  /// Eq 12's |d| of the point of one row of fixed_terms to its plane, for one particle.
  double FixedDistance(std::int32_t row, const Particle& particle) const;
};

// The voxel of a point at the prior pose when its planes can be looked up there: VoxelIndexOf is in range
// and unclamped (it equals floor(p / voxel)); otherwise nullopt, and the point's search is the literal one.
std::optional<Eigen::Vector3i> UsablePriorVoxel(const Eigen::Vector3d& p_world, const LocalMap& map) {
  if (!p_world.allFinite()) return std::nullopt;
  const Eigen::Vector3i voxel = map.VoxelIndexOf(p_world);  // clamped: compared in double, never cast
  const bool usable = VoxelBlockIndex::InRange(voxel) &&
                      (p_world / map.Params().voxel_size_m).array().floor().matrix() == voxel.cast<double>();
  return usable ? std::optional(voxel) : std::nullopt;
}

// The plane of a voxel's face neighbour (face 2 * axis + side, as SearchFaces numbers them), if any.
std::optional<VoxelPlane> FacePlane(const LocalMap& map, Eigen::Vector3i voxel, int face) {
  voxel[face / 2] += face % 2 == 0 ? -1 : 1;
  return map.PlaneAt(map.VoxelCentre(voxel));
}

std::int32_t AddPlane(const std::optional<VoxelPlane>& plane, std::vector<VoxelPlane>& planes) {
  if (!plane) return -1;
  planes.push_back(*plane);
  return static_cast<std::int32_t>(planes.size() - 1);
}

// Indicators (eq 12) of one particle from its distances, and the sum of its truncated squared distances
// (eq 14's cost, see the header): distance_of(k) is d(T p, M) of evaluated point k.
template <class DistanceOf>
double VoteOnDistances(std::size_t count, double tau_c, DistanceOf&& distance_of,
                       std::vector<std::uint8_t>& votes) {
  double cost = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double d = distance_of(k);
    votes[k] = d < tau_c ? 1 : 0;
    const double truncated = std::min(d, tau_c);
    cost += truncated * truncated;
  }
  return cost;
}

// Eq 14's tempered truncated log-likelihood of a particle from its cost over `count` points.
double LogLikelihood(double cost, std::size_t count) {
  return -cost / static_cast<double>(std::max<std::size_t>(1, count));
}

// The votes and cost with distance(k, p_world) measured at the particle's T p of evaluated point k.
template <class Distance>
double Vote(const Particle& particle, const std::vector<Eigen::Vector3d>& points,
            const std::vector<std::size_t>& idx, double tau_c, Distance&& distance,
            std::vector<std::uint8_t>& votes) {
  return VoteOnDistances(
      idx.size(), tau_c,
      [&](std::size_t k) {
        return distance(k, Eigen::Vector3d(particle.R_world_imu * points[idx[k]] + particle.p_world_imu));
      },
      votes);
}

std::vector<double> NormalisedWeights(const std::vector<double>& log_likelihood, double sigma_d) {
  const double max_ll = *std::max_element(log_likelihood.begin(), log_likelihood.end());
  std::vector<double> w(log_likelihood.size());
  double sum = 0.0;
  for (std::size_t m = 0; m < w.size(); ++m) {
    w[m] = std::exp((log_likelihood[m] - max_ll) / (2.0 * sigma_d * sigma_d));
    sum += w[m];
  }
  for (double& x : w) x /= sum;  // Algorithm 1 line 17
  return w;
}

double EffectiveSampleSize(const std::vector<double>& w) {  // eq 16
  double s = 0.0;
  for (double x : w) s += x * x;
  return 1.0 / s;
}

// Systematic resampling (one uniform offset, M evenly spaced pointers).
std::vector<std::size_t> SystematicResample(const std::vector<double>& w, Rng& rng) {
  const std::size_t M = w.size();
  std::vector<std::size_t> out(M);
  const double step = 1.0 / static_cast<double>(M);
  double u = rng.Uniform() * step, cumulative = w[0];
  std::size_t j = 0;
  for (std::size_t m = 0; m < M; ++m) {
    while (u > cumulative && j + 1 < M) cumulative += w[++j];
    out[m] = j;
    u += step;
  }
  return out;
}

void PriorPlanes::Build(const Particle& prior, const std::vector<Eigen::Vector3d>& points_imu,
                        const std::vector<std::size_t>& idx, const LocalMap& map) {
  points.assign(idx.size(), Point{});
  planes.clear();
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3d p_world = prior.R_world_imu * points_imu[idx[k]] + prior.p_world_imu;
    Point& point = points[k];
    point.plane.fill(-1);
    const std::optional<Eigen::Vector3i> voxel = UsablePriorVoxel(p_world, map);
    if (!voxel) continue;
    point.usable = true;
    point.voxel = *voxel;
    point.plane[0] = AddPlane(map.PlaneAt(map.VoxelCentre(point.voxel)), planes);
    if (point.plane[0] >= 0) continue;  // the faces are searched only when the own voxel has no plane
    for (int face = 0; face < 6; ++face)
      point.plane[1 + face] = AddPlane(FacePlane(map, point.voxel, face), planes);
  }
}

// Eq 12 with the correspondence fixed at the prior: DistanceToMap's search run once, at the prior pose,
// so that every particle that moves the point by less than a voxel (fixed_range_m) measures the same
// point-plane pair. The particles then agree or disagree on one correspondence, as a point-to-plane update
// would use it, and each vote is one plane distance; with the point inside its prior voxel this equals
// the search per particle whenever the faces are taken in the same order (tests/features/pgff_speed_test.cc).
// The planes are those Build would look up (the voxel's own, then the face neighbours' by their centres),
// fetched only as far as the search goes.
void PriorPlanes::FixCorrespondences(const Particle& prior, const std::vector<Eigen::Vector3d>& points_imu,
                                     const std::vector<std::size_t>& idx, const LocalMap& map, double max_m) {
  const double v = map.Params().voxel_size_m;
  planes.clear();
  prior_plane.assign(idx.size(), -1);
  voxel_m = v;
  fixed_range_m.assign(idx.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3d p_world = prior.R_world_imu * points_imu[idx[k]] + prior.p_world_imu;
    const std::optional<Eigen::Vector3i> usable = UsablePriorVoxel(p_world, map);
    if (!usable) continue;  // Build's unusable points: no plane
    const Eigen::Vector3i& voxel = *usable;
    fixed_range_m[k] = points_imu[idx[k]].norm();
    std::optional<VoxelPlane> plane;
    const VoxelPlane* found = nullptr;
    SearchFaces(
        p_world, voxel.cast<double>(), v, max_m,
        [&](int face, const Eigen::Vector3d&) {
          plane = face < 0 ? map.PlaneAt(map.VoxelCentre(voxel)) : FacePlane(map, voxel, face);
          return plane ? &*plane : nullptr;
        },
        &found);
    if (found != nullptr) prior_plane[k] = AddPlane(plane, planes);
  }
  t_ref = prior.p_world_imu;
  fixed_terms.resize(static_cast<Eigen::Index>(planes.size()), 13);
  prior_distance.assign(planes.size(), 0.0);
  for (std::size_t k = 0; k < idx.size(); ++k) {
    if (prior_plane[k] < 0) continue;
    const VoxelPlane& plane = planes[static_cast<std::size_t>(prior_plane[k])];
    const Eigen::Vector3d& n = plane.normal_world;
    const Eigen::Vector3d& p = points_imu[idx[k]];
    auto row = fixed_terms.row(prior_plane[k]);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) row(3 * i + j) = n[i] * p[j];
      row(9 + i) = n[i];
    }
    row(12) = n.dot(t_ref - plane.mean_world);
    prior_distance[static_cast<std::size_t>(prior_plane[k])] =
        n.dot(prior.R_world_imu * p) + row(12);  // n . (R p + t_ref - mean), t_ref = the prior's t
  }
}

double PriorPlanes::FixedDistance(std::int32_t row, const Particle& particle) const {
  const auto f = fixed_terms.row(row);
  double d = f(12);
  for (int i = 0; i < 3; ++i) {  // a fixed order of terms: the same bytes at any vector width
    for (int j = 0; j < 3; ++j) d += f(3 * i + j) * particle.R_world_imu(i, j);
  }
  for (int i = 0; i < 3; ++i) d += f(9 + i) * (particle.p_world_imu[i] - t_ref[i]);
  return std::abs(d);
}

double PriorPlanes::Distance(std::size_t k, const Eigen::Vector3d& p_world, const LocalMap& map,
                             double max_m) const {
  const Point& point = points[k];
  const double v = map.Params().voxel_size_m;
  const Eigen::Vector3d floor_of_p = (p_world / v).array().floor().matrix();
  if (!point.usable || !p_world.allFinite() || floor_of_p != point.voxel.cast<double>() ||
      map.VoxelIndexOf(p_world) != point.voxel) {
    return ParticleConsensus::DistanceToMap(p_world, map, max_m);
  }
  return SearchFaces(p_world, floor_of_p, v, max_m, [&](int face, const Eigen::Vector3d&) {
    const std::int32_t j = point.plane[1 + face];
    return j < 0 ? nullptr : &planes[j];
  });
}

struct SetEvaluation {
  std::vector<double> weights;
  /// [particle][j]: the vote on evaluated point voted[j] (every evaluated point unless `settled` is set).
  std::vector<std::vector<std::uint8_t>> votes;
  std::vector<std::size_t> voted;
  /// Per evaluated point, with correspondence_at_prior: kVoted, or the vote every particle gives.
  std::vector<std::uint8_t> settled;
};
constexpr std::uint8_t kVoted = 0, kAllOne = 1, kAllZero = 2;

// correspondence_at_prior: the votes and the eq 14 cost of the points no particle can move across tau_c.
// A particle R = R_prior Exp(dtheta), t = t_prior + dt moves point k by at most |dtheta| |p_k| + |dt| <=
// B_k = max|dtheta| |p_k| + max|dt| (PriorPlanes::fixed_range_m). Where B_k < one voxel every particle keeps
// the prior's plane, and the distance stays within B_k of the prior's d0_k; where also |d0_k| + B_k < tau_c
// (or |d0_k| - B_k > tau_c, or no plane) every particle votes 1 (0). An IMU prior (millimetres) settles
// nearly every point, and the settled points' cost needs no per-particle pass: on them d is affine in the
// pose, d_k = d0_k + f_k . dg (f_k: row k of fixed_terms' columns 0-11, dg: the particle's columns minus
// the prior's), so sum_k d_k^2 = [dg; 1]^T X^T X [dg; 1] with X = [f_k, d0_k] over the points voting 1 --
// one 13 x 13 matrix per frame instead of a distance per particle and point (issue 22). The other points
// vote per particle as before. Votes match the per-particle pass exactly (the margin covers the affine
// form's rounding); the cost matches it to rounding.
struct SettledPoints {
  Eigen::Matrix<double, 13, 13> moments =
      Eigen::Matrix<double, 13, 13>::Zero();  ///< X^T X (upper) of kAllOne
  std::size_t all_zero = 0;

  /// Fills state (per evaluated point: kVoted, kAllOne or kAllZero) and voted (the kVoted points) of the
  /// set's SetEvaluation. settle = false leaves every point kVoted (ConsensusParams::settle_votes).
  SettledPoints(const std::vector<Particle>& particles, const PriorPlanes& pp, double tau_c, bool settle,
                std::vector<std::uint8_t>& state, std::vector<std::size_t>& voted) {
    constexpr double kMarginM = 1e-9;  // >> the affine form's rounding (~1e-13 m at 50 m range)
    double max_dtheta = 0.0, max_dt = 0.0;
    for (const Particle& particle : particles) {
      max_dtheta = std::max(max_dtheta, particle.delta.head<3>().norm());
      max_dt = std::max(max_dt, particle.delta.tail<3>().norm());
    }
    const std::size_t count = pp.prior_plane.size();
    state.assign(count, kVoted);
    Eigen::Matrix<double, 13, 1> x;
    for (std::size_t k = 0; k < count; ++k) {
      const double range_m = pp.fixed_range_m[k];
      if (!settle || !std::isfinite(range_m)) {
        voted.push_back(k);
        continue;
      }
      const double bound_m = max_dtheta * range_m + max_dt;
      if (!(bound_m < pp.voxel_m)) {
        voted.push_back(k);
        continue;
      }
      const std::int32_t row = pp.prior_plane[k];
      if (row < 0) {
        state[k] = kAllZero;
        ++all_zero;
        continue;
      }
      x.head<12>() = pp.fixed_terms.row(row).head<12>().transpose();
      x[12] = pp.prior_distance[static_cast<std::size_t>(row)];
      if (std::abs(x[12]) + bound_m + kMarginM < tau_c) {
        state[k] = kAllOne;
        moments.selfadjointView<Eigen::Upper>().rankUpdate(x);
      } else if (std::abs(x[12]) - bound_m - kMarginM > tau_c) {
        state[k] = kAllZero;
        ++all_zero;
      } else {
        voted.push_back(k);
      }
    }
  }
  /// Sum over the kAllOne points of the particle's squared distances (the quadratic form above).
  double AllOneCost(const Particle& particle, const Particle& prior) const {
    Eigen::Matrix<double, 13, 1> dg;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) dg[3 * i + j] = particle.R_world_imu(i, j) - prior.R_world_imu(i, j);
      dg[9 + i] = particle.p_world_imu[i] - prior.p_world_imu[i];
    }
    dg[12] = 1.0;
    return dg.dot(moments.selfadjointView<Eigen::Upper>() * dg);
  }
};

// prior_planes: null for the literal search per particle and point. prior: the particle at the prior pose.
SetEvaluation EvaluateSet(const std::vector<Particle>& particles, const Particle& prior,
                          const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& idx,
                          const LocalMap& map, const ConsensusParams& p, const PriorPlanes* prior_planes) {
  SetEvaluation e;
  std::vector<double> ll(particles.size());
  const auto literal = [&](std::size_t, const Eigen::Vector3d& q) {
    return ParticleConsensus::DistanceToMap(q, map, p.tau_c_m);
  };
  const auto cached = [&](std::size_t k, const Eigen::Vector3d& q) {
    return prior_planes->Distance(k, q, map, p.tau_c_m);
  };
  const bool fixed_path = prior_planes != nullptr && p.correspondence_at_prior;
  std::optional<SettledPoints> settled;
  if (fixed_path) {
    settled.emplace(particles, *prior_planes, p.tau_c_m, p.settle_votes, e.settled, e.voted);
  } else {
    e.voted.resize(idx.size());
    std::iota(e.voted.begin(), e.voted.end(), std::size_t{0});
  }
  e.votes.assign(particles.size(), std::vector<std::uint8_t>(e.voted.size()));
  // Particles are independent (each writes its own ll and votes): parallel, thread-count independent.
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, particles.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t m = r.begin(); m != r.end(); ++m) {
          if (prior_planes == nullptr) {
            ll[m] =
                LogLikelihood(Vote(particles[m], points, idx, p.tau_c_m, literal, e.votes[m]), idx.size());
          } else if (fixed_path) {
            const Particle& particle = particles[m];
            const PriorPlanes& pp = *prior_planes;
            const double dtheta = particle.delta.head<3>().norm(), dt = particle.delta.tail<3>().norm();
            const auto fixed = [&](std::size_t j) {
              const std::size_t k = e.voted[j];
              if (dtheta * pp.fixed_range_m[k] + dt >= pp.voxel_m) {  // it may move the point a voxel
                return literal(k,
                               Eigen::Vector3d(particle.R_world_imu * points[idx[k]] + particle.p_world_imu));
              }
              const std::int32_t row = pp.prior_plane[k];
              return row < 0 ? std::numeric_limits<double>::infinity() : pp.FixedDistance(row, particle);
            };
            const double cost = VoteOnDistances(e.voted.size(), p.tau_c_m, fixed, e.votes[m]) +
                                settled->AllOneCost(particle, prior) +
                                static_cast<double>(settled->all_zero) * p.tau_c_m * p.tau_c_m;
            ll[m] = LogLikelihood(cost, idx.size());
          } else {
            ll[m] = LogLikelihood(Vote(particles[m], points, idx, p.tau_c_m, cached, e.votes[m]), idx.size());
          }
        }
      });
  e.weights = NormalisedWeights(ll, p.sigma_d_m);
  return e;
}

}  // namespace

ParticleConsensus::ParticleConsensus(const ConsensusParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {}

int ParticleConsensus::ParticleCount(const PoseCovariance& Sigma_pose) const {
  if (!params_.adaptive_count || params_.ablation == ConsensusAblation::kNoCoupling)
    return params_.num_particles;
  const double extra = std::floor(params_.kappa * Sigma_pose.trace());
  return static_cast<int>(std::min<double>(params_.m_max, params_.m_min + std::max(0.0, extra)));
}

double ParticleConsensus::DistanceToMap(const Eigen::Vector3d& p_world, const LocalMap& map, double max_m) {
  const double v = map.Params().voxel_size_m;
  std::optional<VoxelPlane> found;
  return SearchFaces(p_world, (p_world / v).array().floor().matrix(), v, max_m,
                     [&](int, const Eigen::Vector3d& q) {
                       found = map.PlaneAt(q);
                       return found ? &*found : nullptr;
                     });
}

ConsensusResult ParticleConsensus::Evaluate(const std::vector<Eigen::Vector3d>& points_imu,
                                            const std::vector<bool>& evaluate, const NavState& prior,
                                            const PoseCovariance& Sigma_pose, const LocalMap& map) {
  ConsensusResult r;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < points_imu.size(); ++i) {
    if (evaluate[i]) idx.push_back(i);
  }
  r.evaluated = idx.size();
  r.consensus.assign(points_imu.size(), std::numeric_limits<double>::quiet_NaN());
  r.num_particles = ParticleCount(Sigma_pose);
  std::vector<Particle> particles;
  for (int m = 0; m < r.num_particles; ++m) {  // eq 11
    particles.push_back(MakeParticle(prior, rng_.MultivariateGaussian(Sigma_pose)));
  }
  PriorPlanes prior_planes;
  const bool use_planes = params_.reuse_prior_planes || params_.correspondence_at_prior;
  const Particle prior_particle = MakeParticle(prior, Eigen::Matrix<double, 6, 1>::Zero());
  if (params_.correspondence_at_prior) {
    prior_planes.FixCorrespondences(prior_particle, points_imu, idx, map, params_.tau_c_m);
  } else if (use_planes) {
    prior_planes.Build(prior_particle, points_imu, idx, map);
  }
  const PriorPlanes* planes = use_planes ? &prior_planes : nullptr;
  SetEvaluation set = EvaluateSet(particles, prior_particle, points_imu, idx, map, params_, planes);
  r.n_eff = r.n_eff_after = EffectiveSampleSize(set.weights);
  if (r.n_eff < params_.gamma * r.num_particles) {  // eqs 16-17
    PoseCovariance jitter = params_.eta * Sigma_pose;
    if (params_.ablation == ConsensusAblation::kNoCoupling) {
      jitter.setZero();
      jitter.diagonal() << Eigen::Vector3d::Constant(params_.fixed_jitter_rot_rad *
                                                     params_.fixed_jitter_rot_rad),
          Eigen::Vector3d::Constant(params_.fixed_jitter_pos_m * params_.fixed_jitter_pos_m);
    }
    std::vector<Particle> resampled;
    for (std::size_t j : SystematicResample(set.weights, rng_)) {
      resampled.push_back(MakeParticle(prior, particles[j].delta + rng_.MultivariateGaussian(jitter)));
    }
    particles = std::move(resampled);
    set = EvaluateSet(particles, prior_particle, points_imu, idx, map, params_, planes);
    r.n_eff_after = EffectiveSampleSize(set.weights);
    r.resampled = true;
  }
  r.max_weight = *std::max_element(set.weights.begin(), set.weights.end());
  r.settled = set.settled.empty() ? 0 : set.settled.size() - set.voted.size();  // empty: every point voted
  // Algorithm 1 line 19. A point every particle votes 1 on gets the sum of the weights, as the loop gives it.
  double all_one = 0.0;
  for (std::size_t m = 0; m < particles.size(); ++m) all_one += set.weights[m];  // = weights[m] * vote 1
  for (std::size_t k = 0; k < set.settled.size(); ++k) {
    if (set.settled[k] != kVoted) r.consensus[idx[k]] = set.settled[k] == kAllOne ? all_one : 0.0;
  }
  for (std::size_t j = 0; j < set.voted.size(); ++j) {
    double c = 0.0;
    for (std::size_t m = 0; m < particles.size(); ++m) c += set.weights[m] * set.votes[m][j];
    r.consensus[idx[set.voted[j]]] = c;
  }
  return r;
}

}  // namespace pgff

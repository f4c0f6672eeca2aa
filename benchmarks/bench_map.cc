// Speed of the local map (issue 4: "measure it against Open3D's KD-tree and pick by numbers").
//
// Data: HDL-32E-like sweeps (32 rings, -30.67..+10.67 deg, 0.2 deg azimuth, 100 m, 2 cm range noise) ray cast
// in an analytic street (ground, facades, parked cars, poles) from a sensor driving at 8 m/s, 10 Hz; each
// sweep voxel-downsampled at 0.5 m in the world frame at 0.4 m (~9k points, what the odometry inserts). The
// map is grown frame by frame (Insert + RemoveFar) until it holds 400k points (the street saturates at ~420k
// within the default 100 m extent). Queries: the next sweep's downsampled points under a 5 cm / 0.3 deg pose
// error, as the IEKF's first correspondence search sees them.
//
// Open3D 0.16's KDTreeFlann (nanoflann) is static: a map built on it must be rebuilt to take new points,
// so its "insert" is a build over the whole map. Run with the default 5 repetitions and read the medians
// (and the minima, which are steadier on a shared machine).
#include <benchmark/benchmark.h>
#include <open3d/geometry/KDTreeFlann.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "pgff/common/rng.h"
#include "pgff/map/local_map.h"

namespace {

using pgff::LocalMap;
using pgff::LocalMapParams;
using pgff::Rng;
using Points = std::vector<Eigen::Vector3d>;

struct Box {
  Eigen::Vector3d lo, hi;
};
struct Pole {
  Eigen::Vector2d centre;
  double radius, z_top;
};
struct Crown {  // a tree crown: returns scatter inside the sphere like foliage does
  Eigen::Vector3d centre;
  double radius;
};

constexpr double kGroundZ = -1.8;
constexpr double kMaxRange = 100.0;
constexpr double kSpeedMps = 8.0;
constexpr double kScanRateHz = 10.0;
constexpr double kFrameLeafM = 0.4;  // registration downsampling of each sweep

struct Street {
  std::vector<Box> boxes;
  std::vector<Pole> poles;
  std::vector<Crown> crowns;
};

Street MakeStreet(Rng& rng, double length_m) {
  Street s;
  for (int side : {-1, 1}) {
    for (double x = -120.0; x < length_m + 120.0;) {  // facades, with gaps and side streets
      const double len = rng.Uniform(8.0, 25.0), setback = rng.Uniform(9.0, 16.0),
                   depth = rng.Uniform(10, 20);
      const double y0 = side * setback, y1 = side * (setback + depth);
      s.boxes.push_back(
          {{x, std::min(y0, y1), kGroundZ}, {x + len, std::max(y0, y1), kGroundZ + rng.Uniform(6, 25)}});
      x += len + (rng.Uniform() < 0.3 ? rng.Uniform(15.0, 40.0) : rng.Uniform(0.0, 8.0));
    }
    for (double x = -120.0; x < length_m + 120.0;) {  // a second row of buildings behind the first
      const double len = rng.Uniform(10.0, 30.0), setback = rng.Uniform(35.0, 50.0);
      const double y0 = side * setback, y1 = side * (setback + 15.0);
      s.boxes.push_back(
          {{x, std::min(y0, y1), kGroundZ}, {x + len, std::max(y0, y1), kGroundZ + rng.Uniform(10, 40)}});
      x += len + rng.Uniform(5.0, 15.0);
    }
    for (double x = -120.0; x < length_m + 120.0; x += rng.Uniform(4.0, 9.0)) {  // street and yard trees
      const Eigen::Vector2d trunk(
          x, side * (rng.Uniform() < 0.6 ? rng.Uniform(7.0, 8.0) : rng.Uniform(18.0, 34.0)));
      const double radius = rng.Uniform(1.5, 3.0);
      s.poles.push_back({trunk, 0.2, kGroundZ + 2.5});
      s.crowns.push_back({{trunk.x(), trunk.y(), kGroundZ + 2.5 + radius}, radius});
    }
    for (double x = -120.0; x < length_m + 120.0; x += rng.Uniform(5.0, 14.0)) {  // parked cars
      const double y = side * rng.Uniform(4.5, 5.5);
      s.boxes.push_back({{x, y - 0.9, kGroundZ + 0.2}, {x + 4.5, y + 0.9, kGroundZ + 1.5}});
    }
    for (double x = -120.0; x < length_m + 120.0; x += rng.Uniform(10.0, 15.0)) {  // poles
      s.poles.push_back({{x, side * 6.8}, 0.15, kGroundZ + 5.0});
    }
  }
  return s;
}

double HitBox(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d) {
  const Eigen::Vector3d t0 = (b.lo - o).cwiseProduct(inv_d), t1 = (b.hi - o).cwiseProduct(inv_d);
  const double t_near = t0.cwiseMin(t1).maxCoeff(), t_far = t0.cwiseMax(t1).minCoeff();
  return (t_near <= t_far && t_near > 0.0) ? t_near : kMaxRange + 1;
}

double HitCrown(const Crown& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double depth_fraction) {
  const Eigen::Vector3d oc = o - c.centre;
  const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - c.radius * c.radius);
  if (disc < 0.0) return kMaxRange + 1;
  const double t_in = -b - std::sqrt(disc), t_out = -b + std::sqrt(disc);
  if (t_in <= 0.0) return kMaxRange + 1;
  return t_in + depth_fraction * 0.5 * (t_out - t_in);
}

double HitPole(const Pole& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector2d oc = o.head<2>() - p.centre, dd = d.head<2>();
  const double a = dd.squaredNorm(), b = oc.dot(dd), c = oc.squaredNorm() - p.radius * p.radius;
  const double disc = b * b - a * c;
  if (a < 1e-12 || disc < 0.0) return kMaxRange + 1;
  const double t = (-b - std::sqrt(disc)) / a;
  const double z = o.z() + t * d.z();
  return (t > 0.0 && z >= kGroundZ && z <= p.z_top) ? t : kMaxRange + 1;
}

/// One sweep from `origin`, downsampled at `leaf_m` in the world frame (first point of each voxel kept).
Points SimulateSweep(const Street& street, const Eigen::Vector3d& origin, double yaw, Rng& rng,
                     double leaf_m) {
  std::vector<const Box*> boxes;
  for (const Box& b : street.boxes) {
    const Eigen::Vector3d nearest = origin.cwiseMax(b.lo).cwiseMin(b.hi);
    if ((nearest - origin).norm() < kMaxRange) boxes.push_back(&b);
  }
  std::vector<const Pole*> poles;
  for (const Pole& p : street.poles) {
    if ((p.centre - origin.head<2>()).norm() < kMaxRange) poles.push_back(&p);
  }
  std::vector<const Crown*> crowns;
  for (const Crown& c : street.crowns) {
    if ((c.centre - origin).norm() < kMaxRange) crowns.push_back(&c);
  }
  Points raw;
  constexpr double kDeg = std::numbers::pi / 180.0;
  for (int firing = 0; firing < 1800; ++firing) {
    const double az = yaw + firing * 0.2 * kDeg;
    for (int ring = 0; ring < 32; ++ring) {
      const double el = (-30.67 + ring * 41.34 / 31.0) * kDeg;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3d inv_d = d.cwiseInverse();
      double t = d.z() < 0.0 ? (kGroundZ - origin.z()) / d.z() : kMaxRange + 1;
      for (const Box* b : boxes) t = std::min(t, HitBox(*b, origin, inv_d));
      for (const Pole* p : poles) t = std::min(t, HitPole(*p, origin, d));
      const double depth_fraction = rng.Uniform();
      for (const Crown* c : crowns) t = std::min(t, HitCrown(*c, origin, d, depth_fraction));
      if (t < 1.0 || t > kMaxRange) continue;
      raw.push_back(origin + (t + rng.Gaussian(0.0, 0.02)) * d);
    }
  }
  std::unordered_map<std::uint64_t, std::size_t> seen;
  Points kept;
  for (const Eigen::Vector3d& p : raw) {
    const Eigen::Vector3i v = (p / leaf_m).array().floor().cast<int>();
    const std::uint64_t key = (static_cast<std::uint64_t>(v.x() + (1 << 20)) << 42) |
                              (static_cast<std::uint64_t>(v.y() + (1 << 20)) << 21) |
                              static_cast<std::uint64_t>(v.z() + (1 << 20));
    if (seen.emplace(key, kept.size()).second) kept.push_back(p);
  }
  return kept;
}

struct Data {
  Street street;
  std::vector<Points> frames;  // downsampled sweeps, world frame
  std::vector<Eigen::Vector3d> origins;
  std::size_t build_frames = 0;   // frames inserted to reach the target map size
  std::unique_ptr<LocalMap> map;  // after build_frames
  Points map_points;
  Points queries;  // frame build_frames under a small pose error
};

Eigen::Vector3d Origin(int frame) {
  return {kSpeedMps / kScanRateHz * frame, 0.3 * std::sin(0.05 * frame), 0.0};
}

std::unique_ptr<Data> MakeData(std::size_t target_points, int extra_frames) {
  auto data = std::make_unique<Data>();
  Rng rng(2024);
  data->street = MakeStreet(rng, 1200.0);
  data->map = std::make_unique<LocalMap>(LocalMapParams{});
  for (int f = 0;; ++f) {
    data->origins.push_back(Origin(f));
    data->frames.push_back(
        SimulateSweep(data->street, data->origins.back(), 0.02 * std::sin(0.1 * f), rng, kFrameLeafM));
    if (data->build_frames == 0) {
      data->map->Insert(data->frames.back());
      data->map->RemoveFar(data->origins.back());
      if (data->map->NumPoints() >= target_points) data->build_frames = data->frames.size();
    } else if (static_cast<int>(data->frames.size()) >= static_cast<int>(data->build_frames) + extra_frames) {
      break;
    }
    if (f > 3000) break;  // the street is too short for the target: use what there is
  }
  if (data->build_frames == 0) data->build_frames = data->frames.size();
  data->map_points = data->map->Points();
  const Eigen::Isometry3d error = Eigen::Translation3d(0.04, -0.03, 0.01) *
                                  Eigen::AngleAxisd(0.3 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d o = data->origins[data->build_frames];
  for (const Eigen::Vector3d& p : data->frames[data->build_frames])
    data->queries.push_back(o + error * (p - o));
  return data;
}

Eigen::MatrixXd AsMatrix(const Points& points) {
  Eigen::MatrixXd m(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) m.col(static_cast<Eigen::Index>(i)) = points[i];
  return m;
}

void SetCounters(benchmark::State& state, const Data& d) {
  state.counters["map_points"] = static_cast<double>(d.map_points.size());
  state.counters["queries"] = static_cast<double>(d.queries.size());
}

// --- building / inserting ---

void BM_LocalMapBuildFromFrames(benchmark::State& state, const Data* d) {
  for (auto _ : state) {
    LocalMap map{LocalMapParams{}};
    for (std::size_t f = 0; f < d->build_frames; ++f) {
      map.Insert(d->frames[f]);
      map.RemoveFar(d->origins[f]);
    }
    benchmark::DoNotOptimize(map.NumPoints());
  }
  state.counters["frames"] = static_cast<double>(d->build_frames);
  SetCounters(state, *d);
}

void BM_LocalMapInsertFrame(benchmark::State& state, const Data* d) {
  // The drive goes on from the ~400k-point map: one frame (Insert + RemoveFar) per iteration. The first
  // extra frame is inserted untimed, so the copy's exactly-sized vectors grow once outside the timing.
  LocalMap map = *d->map;
  map.Insert(d->frames[d->build_frames]);
  map.RemoveFar(d->origins[d->build_frames]);
  std::size_t f = d->build_frames + 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.Insert(d->frames[f]));
    benchmark::DoNotOptimize(map.RemoveFar(d->origins[f]));
    ++f;
  }
  state.counters["frame_points"] = static_cast<double>(d->frames[d->build_frames].size());
  SetCounters(state, *d);
}

void BM_LocalMapInsertPoints(benchmark::State& state, const Data* d) {
  // Insert of the 500k map points into an empty map (same work as the KD-tree build below).
  for (auto _ : state) {
    LocalMap map{LocalMapParams{}};
    benchmark::DoNotOptimize(map.Insert(d->map_points));
  }
  SetCounters(state, *d);
}

void BM_Open3DKdTreeBuild(benchmark::State& state, const Data* d) {
  const Eigen::MatrixXd matrix = AsMatrix(d->map_points);
  for (auto _ : state) {
    open3d::geometry::KDTreeFlann tree(matrix);
    benchmark::DoNotOptimize(&tree);
  }
  SetCounters(state, *d);
}

// --- queries: k = 5 for every query point ---

void BM_LocalMapKnn5(benchmark::State& state, const Data* d) {
  const LocalMapParams params;
  std::vector<Eigen::Vector3d> out;
  std::vector<double> d2;
  for (auto _ : state) {
    int found = 0;
    for (const Eigen::Vector3d& q : d->queries)
      found += d->map->KNearest(q, 5, params.max_neighbour_distance_m, out, &d2);
    benchmark::DoNotOptimize(found);
  }
  SetCounters(state, *d);
}

void BM_Open3DKnn5(benchmark::State& state, const Data* d) {
  const Eigen::MatrixXd matrix = AsMatrix(d->map_points);  // kept alive: the tree may reference it
  const open3d::geometry::KDTreeFlann tree(matrix);
  std::vector<int> indices;
  std::vector<double> d2;
  for (auto _ : state) {
    int found = 0;
    for (const Eigen::Vector3d& q : d->queries) found += tree.SearchKNN(q, 5, indices, d2);
    benchmark::DoNotOptimize(found);
  }
  SetCounters(state, *d);
}

void BM_LocalMapFitPlane(benchmark::State& state, const Data* d) {
  for (auto _ : state) {
    int valid = 0;
    for (const Eigen::Vector3d& q : d->queries) valid += d->map->FitPlane(q, 0.1).valid;
    benchmark::DoNotOptimize(valid);
  }
  SetCounters(state, *d);
}

void BM_LocalMapFitPlanesBatch(benchmark::State& state, const Data* d) {
  for (auto _ : state) benchmark::DoNotOptimize(d->map->FitPlanes(d->queries, 0.1).size());
  SetCounters(state, *d);
}

void BM_LocalMapPlaneAt(benchmark::State& state, const Data* d) {
  for (auto _ : state) {
    int inliers = 0;
    for (const Eigen::Vector3d& q : d->queries) {
      const std::optional<pgff::VoxelPlane> plane = d->map->PlaneAt(q);
      inliers += plane && std::abs(plane->SignedDistance(q)) < 0.2;
    }
    benchmark::DoNotOptimize(inliers);
  }
  SetCounters(state, *d);
}

}  // namespace

constexpr int kInsertFrames = 30;  // frames driven on from the built map per repetition

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const std::unique_ptr<Data> data = MakeData(400000, kInsertFrames + 1);
  std::printf("bench_map: %zu frames to a %zu-point map (%zu voxels); %zu points per frame; %zu queries\n",
              data->build_frames, data->map_points.size(), data->map->NumVoxels(),
              data->frames[data->build_frames].size(), data->queries.size());
  const auto add = [&](const char* name, void (*fn)(benchmark::State&, const Data*)) {
    return benchmark::RegisterBenchmark(name, fn, data.get())
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(5)
        ->ComputeStatistics(
            "min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); })
        ->ReportAggregatesOnly(true);
  };
  add("LocalMap/BuildFromFrames", BM_LocalMapBuildFromFrames);
  add("LocalMap/InsertFrame", BM_LocalMapInsertFrame)->Iterations(kInsertFrames);
  add("LocalMap/Insert500k", BM_LocalMapInsertPoints);
  add("Open3D/KdTreeBuild500k", BM_Open3DKdTreeBuild);
  add("LocalMap/Knn5", BM_LocalMapKnn5);
  add("Open3D/Knn5", BM_Open3DKnn5);
  add("LocalMap/FitPlane", BM_LocalMapFitPlane);
  add("LocalMap/FitPlanesBatch", BM_LocalMapFitPlanesBatch);
  add("LocalMap/PlaneAt", BM_LocalMapPlaneAt);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Internal to the worlds built along a given path (BuildWorldAlongPath): the path resampled finely with
// its along-route distance and smoothed direction, clearance queries against it, oriented footprints and
// their placement, and the two kinds of scenery (street, corridor walls). Include only from
// src/sim/worlds_path*.cc.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "worlds_internal.h"

namespace pgff::sim::internal {

// ---------------------------------------------------------------- the path (worlds_path_index.cc)

struct PathSample {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double z = 0.0;    ///< ground height under the platform, m
  double s_m = 0.0;  ///< along-route distance (3-D, as RouteSegment and SegmentsAsFrames count it)
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();  ///< smoothed horizontal direction of travel (unit)
  Eigen::Vector2d Left() const { return {-dir.y(), dir.x()}; }
};

/// A rectangle in the ground plane: half.x() along `axis`, half.y() across it.
struct OrientedRect {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  ///< unit
  Eigen::Vector2d half = Eigen::Vector2d::Zero();

  Eigen::Vector2d Across() const { return {-axis.y(), axis.x()}; }
  double YawRad() const;
  Footprint Bounds() const;
  double DistanceTo(const Eigen::Vector2d& p) const;
  /// Separating-axis test on the rectangles grown by gap_m.
  bool Overlaps(const OrientedRect& other, double gap_m) const;
};

/// The route resampled every step_m with directions smoothed over +-direction_window_m, bucketed on a grid;
/// along-route distances start at first_s_m (negative when the route was extended before its start).
/// Distances are to the sampled polyline, reduced by step_m / 2 so that they never exceed the true ones.
class PathIndex {
 public:
  PathIndex(const std::vector<RouteWaypoint>& route, double step_m, double direction_window_m,
            double first_s_m = 0.0);

  const std::vector<PathSample>& Samples() const { return samples_; }
  double StepM() const { return step_m_; }
  double StartS() const { return samples_.front().s_m; }
  double EndS() const { return samples_.back().s_m; }
  /// The sample nearest along-route distance s_m (clamped to the route).
  const PathSample& AtS(double s_m) const;
  /// Index of the sample nearest to p horizontally, or -1 when none is within max_m.
  int Nearest(const Eigen::Vector2d& p, double max_m) const;
  /// Horizontal distance to the path (max_m when farther).
  double DistanceTo(const Eigen::Vector2d& p, double max_m) const;
  double DistanceTo(const OrientedRect& rect, double max_m) const;
  double DistanceToSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double max_m) const;
  /// f(index) for every sample in the grid cells overlapping the box (a superset of the samples in it).
  template <class F>
  void ForEachIn(const Footprint& box, F&& f) const {
    const auto cell = [&](double v, double lo, int n) {
      return std::clamp(static_cast<int>(std::floor((v - lo) / cell_m_)), 0, n - 1);
    };
    if (!box.Overlaps(extent_, 0.0)) return;
    const int i0 = cell(box.min_xy.x(), extent_.min_xy.x(), num_x_),
              i1 = cell(box.max_xy.x(), extent_.min_xy.x(), num_x_);
    const int j0 = cell(box.min_xy.y(), extent_.min_xy.y(), num_y_),
              j1 = cell(box.max_xy.y(), extent_.min_xy.y(), num_y_);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        for (int k : cells_[static_cast<std::size_t>(j) * num_x_ + i]) f(k);
      }
    }
  }

 private:
  template <class Dist>
  double MinDistance(const Footprint& box, double max_m, Dist&& distance) const;

  std::vector<PathSample> samples_;
  double step_m_;
  double cell_m_ = 5.0;
  Footprint extent_;
  int num_x_ = 0, num_y_ = 0;
  std::vector<std::vector<int>> cells_;
};

/// Label of the route segment containing along-route distance s_m (the last one beyond the end).
const std::string& LabelAt(const std::vector<RouteSegment>& segments, double s_m);
inline bool IsCorridorLabel(const std::string& label) {
  return label == "corridor" || label == "degenerate";
}

/// "open" / "corridor" / "degenerate" stretches of the route for the kind (see BuildWorldAlongPath).
std::vector<RouteSegment> PlanPathSegments(const std::string& kind, double length_m,
                                           const WorldParams& params, Rng& rng);

// ---------------------------------------------------------------- ground (worlds_path_index.cc)

/// Ground following the path: at each vertex a Gaussian-weighted plane fit to the path's heights (exact on
/// a straight slope, also at the path's ends), plus smooth noise that grows from 0 at flat_half_m from the
/// path to params.ground_roughness_m 8 m farther. Vertices farther than band_m + 10 m get the mean height.
HeightGrid MakePathGround(const PathIndex& path, const WorldParams& params, double flat_half_m, double band_m,
                          double cell_m, Rng& rng);

// ---------------------------------------------------------------- placement (worlds_path_street.cc)

/// Places meshes on the ground where their oriented footprints keep clear of the whole path and of one
/// another. Layers as OutdoorPlacer's: tree crowns overhang what stands on the ground, solids overlap
/// nothing.
class PathPlacer {
 public:
  enum class Layer { kGround, kCanopy, kSolid };

  PathPlacer(TriangleMesh& mesh, const HeightGrid& ground, const PathIndex& path, double clearance_m);
  bool Fits(const OrientedRect& f, Layer layer, double gap_m, double clearance_m) const;
  void Occupy(const OrientedRect& f, Layer layer) { occupied_.push_back({f, layer, f.Bounds().Grown(0.0)}); }
  /// Appends part (object frame: base centre at the origin, x along the footprint's axis) at the footprint.
  void Append(const TriangleMesh& part, const OrientedRect& f);
  bool AddTree(const Eigen::Vector2d& xy, Rng& rng);
  bool AddPole(const Eigen::Vector2d& xy, const Eigen::Vector2d& arm_dir, Rng& rng);
  bool AddCar(const Eigen::Vector2d& xy, const Eigen::Vector2d& heading, Rng& rng);
  bool AddBench(const Eigen::Vector2d& xy, const Eigen::Vector2d& along);
  /// A building on footprint f (its front faces wherever; all four facades have windows).
  bool AddBuilding(const OrientedRect& f, double height_m, const BuildingStyle& style, double clearance_m);
  /// Lowest and highest ground over the footprint.
  std::pair<double, double> GroundRange(const OrientedRect& f) const;
  double clearance_m() const { return clearance_m_; }

 private:
  struct Occupied {
    OrientedRect footprint;
    Layer layer;
    Footprint bounds;
  };
  TriangleMesh& mesh_;
  const HeightGrid& ground_;
  const PathIndex& path_;
  double clearance_m_;
  std::vector<Occupied> occupied_;
};

/// Appends part rotated by yaw_rad about z, then shifted by offset.
void AppendTransformed(TriangleMesh& mesh, const TriangleMesh& part, double yaw_rad,
                       const Eigen::Vector3d& offset);

/// Cross-section of the street along the path.
struct StreetLayout {
  bool vehicle = false;
  double road_half_m = 1.5;  ///< asphalt road (vehicle) or paved footpath (walking) either side of the path
  double sidewalk_m = 0.0;   ///< beyond the road (vehicle)
  double clearance_m = 1.5;  ///< of every object from the path, horizontally
  double BuildingLineM() const { return road_half_m + sidewalk_m; }
};
StreetLayout DrawStreetLayout(const WorldParams& params, Rng& rng);

/// Buildings set back from the road, street trees, lamp poles, parked cars or benches along the stretches
/// labelled "open"; with `identical`, one template of each at a fixed pitch (campus) plus landmarks.
void FurnishPathStreet(const PathIndex& path, const std::vector<RouteSegment>& segments,
                       const StreetLayout& street, bool identical, int num_landmarks, PathPlacer& placer,
                       Rng& rng);

// ---------------------------------------------------------------- corridor walls (worlds_path_walls.cc)

struct PathCorridorStyle {
  bool vehicle = false;       ///< an urban canyon of facades instead of an indoor corridor
  double half_width_m = 1.5;  ///< path to wall
  double height_m = 3.0;      ///< ceiling above the floor (walking)
  double door_spacing_m = 6.0, door_width_m = 1.0, door_height_m = 2.1, door_depth_m = 0.2;
  bool doors_staggered = false;
  int door_material = kMatWood;
  bool pillars = false;
  double pillar_width_m = 0.5, pillar_depth_m = 0.25;
  double phase_m = 0.0;  ///< along-route position of the first door
};
PathCorridorStyle DrawPathCorridorStyle(const WorldParams& params, Rng& rng);

/// Walls (and, walking, the ceiling) along the stretches labelled "corridor" or "degenerate", cut where they
/// would come closer than half_width_m - 0.15 m to any part of the path; walls of a later pass that repeat an
/// earlier one are left out. The walls are registered with the placer as solids.
void AddPathCorridor(const PathIndex& path, const std::vector<RouteSegment>& segments,
                     const PathCorridorStyle& style, const HeightGrid& ground, PathPlacer& placer,
                     TriangleMesh& mesh, Rng& rng);

}  // namespace pgff::sim::internal

// The campus world: a regular grid of identical blocks (same building, same trees, same poles), so distinct
// places look alike, a few unique landmarks, and a route that closes loops at the same and other headings.
#include <algorithm>
#include <cmath>
#include <set>

#include "pgff/common/error.h"
#include "worlds_internal.h"

namespace pgff::sim::internal {

namespace {

constexpr int kBlocks = 6;  // per axis; the route keeps to the inner intersections
constexpr double kSidewalkM = 3.0;

// The route over a 3x3 patch of intersections: a loop around two blocks back to the start, the first street
// again at the same heading, then across the loop's middle street (other heading), out through new but
// identical-looking streets, and back down the loop's east side against its first direction.
constexpr int kCanonicalRoute[][2] = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}, {0, 0},
                                      {1, 0}, {1, 1}, {1, 2}, {2, 2}, {2, 1}, {2, 0}};

// One of the eight symmetries of the square, acting on the patch [0, 2]^2.
Eigen::Vector2i Symmetry(const Eigen::Vector2i& p, int which) {
  int x = p.x(), y = p.y();
  if (which & 1) x = 2 - x;
  if (which & 2) y = 2 - y;
  if (which & 4) std::swap(x, y);
  return {x, y};
}

struct BlockItem {
  Eigen::Vector2d xy_block;  ///< relative to the block centre
  TriangleMesh mesh;         ///< base at z = 0
};

/// What every block holds, in block coordinates: drawn once, copied everywhere.
struct BlockTemplate {
  TriangleMesh building;  ///< ground floor at z = 0, sunk below it by kSinkM
  Footprint building_xy;
  std::vector<BlockItem> items;
  double lawn_m = 6.0;  ///< between the sidewalk and the building (the narrower side)
};

constexpr double kSinkM = 1.5;  // covers the ground's variation under one footprint

BlockTemplate MakeBlockTemplate(double block_m, Rng& rng) {
  BlockTemplate t;
  const double half = 0.5 * block_m, lawn_x = rng.Uniform(4.5, 6.5), lawn_y = rng.Uniform(4.5, 6.5);
  t.lawn_m = std::min(lawn_x, lawn_y);
  t.building_xy =
      Footprint::Around(Eigen::Vector2d::Zero(), half - kSidewalkM - lawn_x, half - kSidewalkM - lawn_y);
  const BuildingStyle style = DrawBuildingStyle(rng);
  AddBuilding(t.building, t.building_xy, -kSinkM, 0.0,
              style.storey_m * static_cast<double>(2 + rng.UniformIndex(3)), style);
  const double spacing = rng.Uniform(7.0, 10.0);
  const int per_side = std::max(1, static_cast<int>((block_m - 10.0) / spacing));  // clear of the corners
  for (int side = 0; side < 4; ++side) {
    const Eigen::Vector2d out = side == 0   ? Eigen::Vector2d(1, 0)
                                : side == 1 ? Eigen::Vector2d(0, 1)
                                : side == 2 ? Eigen::Vector2d(-1, 0)
                                            : Eigen::Vector2d(0, -1);
    const Eigen::Vector2d along(-out.y(), out.x());
    for (int k = 0; k < per_side; ++k) {
      double crown = 0.0;
      const double a = (k - 0.5 * (per_side - 1)) * spacing;
      t.items.push_back({out * (half - 1.5) + along * a, MakeTree(rng, &crown)});
    }
    const Eigen::Vector2d corner = (out + along) * (half - 0.5);
    t.items.push_back({corner, MakePole(rng, -(out + along))});
    t.items.push_back({out * (half - kSidewalkM - 0.5 * lawn_x) + along * (0.3 * block_m),
                       MakeBench(std::atan2(along.y(), along.x()))});
  }
  return t;
}

}  // namespace

TriangleMesh MakeLandmark(int kind, Rng& rng, double* half_extent_m) {
  TriangleMesh m;
  if (kind == 0) {  // a tower or chimney
    const double r = rng.Uniform(1.2, 1.8), h = rng.Uniform(15.0, 25.0);
    AddVerticalCylinder(m, Eigen::Vector3d(0, 0, -0.5), r, h + 0.5, 16, kMatConcrete);
    AddBox(m, Eigen::Vector3d(-r - 0.3, -r - 0.3, h), Eigen::Vector3d(r + 0.3, r + 0.3, h + 1.0), kMatMetal);
    *half_extent_m = r + 0.3;
  } else if (kind == 1) {  // a sculpture on a plinth
    AddBox(m, Eigen::Vector3d(-0.8, -0.8, -0.5), Eigen::Vector3d(0.8, 0.8, 1.0), kMatConcrete);
    AddEllipsoid(m, Eigen::Vector3d(0.2, 0, 2.4), Eigen::Vector3d(0.8, 0.5, 1.5), 2, kMatMetal);
    *half_extent_m = 0.8;
  } else if (kind == 2) {  // a glass pavilion
    AddBox(m, Eigen::Vector3d(-1.8, -1.4, -0.3), Eigen::Vector3d(1.8, 1.4, 3.0), kMatGlass);
    AddBox(m, Eigen::Vector3d(-2.1, -1.7, 3.0), Eigen::Vector3d(2.1, 1.7, 3.2), kMatMetal);
    *half_extent_m = 2.1;
  } else {  // a kiosk with a canopy
    AddBox(m, Eigen::Vector3d(-1.2, -1.2, -0.3), Eigen::Vector3d(1.2, 1.2, 2.8), kMatBrick);
    AddBox(m, Eigen::Vector3d(-1.9, -1.9, 2.8), Eigen::Vector3d(1.9, 1.9, 3.0), kMatMetal);
    *half_extent_m = 1.9;
  }
  return m;
}

namespace {

void AddBlock(const BlockTemplate& t, const Eigen::Vector2d& center, const HeightGrid& ground,
              TriangleMesh& mesh) {
  const Footprint fp{t.building_xy.min_xy + center, t.building_xy.max_xy + center};
  const double floor_z = ground.MaxHeightIn(fp.min_xy, fp.max_xy);
  PGFF_CHECK(floor_z - ground.MinHeightIn(fp.min_xy, fp.max_xy) < kSinkM,
             "campus ground too steep for the template");
  AppendTranslated(mesh, t.building, Eigen::Vector3d(center.x(), center.y(), floor_z));
  for (const BlockItem& item : t.items) {
    const Eigen::Vector2d xy = center + item.xy_block;
    AppendTranslated(mesh, item.mesh, Eigen::Vector3d(xy.x(), xy.y(), ground.HeightAt(xy)));
  }
}

// Landmarks go on the lawns of distinct blocks that touch the route, so the route passes close to each.
void AddLandmarks(const StreetGrid& grid, const BlockTemplate& t, const std::vector<Eigen::Vector2i>& nodes,
                  int count, const HeightGrid& ground, TriangleMesh& mesh, Rng& rng) {
  std::set<std::pair<int, int>> candidates;
  for (const Eigen::Vector2i& n : nodes) {
    for (int dx : {-1, 0}) {
      for (int dy : {-1, 0}) candidates.insert({n.x() + dx, n.y() + dy});
    }
  }
  std::vector<std::pair<int, int>> blocks(candidates.begin(), candidates.end());
  std::vector<int> kinds = {0, 1, 2, 3};
  for (int k = 0; k < count && !blocks.empty(); ++k) {
    std::swap(kinds[k], kinds[k + rng.UniformIndex(kinds.size() - k)]);
    const std::size_t pick = rng.UniformIndex(blocks.size());
    const auto [bx, by] = blocks[pick];
    blocks.erase(blocks.begin() + static_cast<std::ptrdiff_t>(pick));
    double half_extent = 0.0;
    const TriangleMesh landmark = MakeLandmark(kinds[k], rng, &half_extent);
    const Footprint block = grid.Block(bx, by);
    // On the lawn in front of one facade, centred between the building and the sidewalk.
    const double side_sign = rng.Uniform() < 0.5 ? 1.0 : -1.0;
    const bool along_x = rng.Uniform() < 0.5;
    const Eigen::Vector2d half_block = 0.5 * block.Size();
    const double offset = (along_x ? half_block.x() : half_block.y()) - kSidewalkM - 0.5 * t.lawn_m;
    const Eigen::Vector2d xy =
        block.Center() + side_sign * offset * (along_x ? Eigen::Vector2d::UnitX() : Eigen::Vector2d::UnitY());
    AppendTranslated(mesh, landmark, Eigen::Vector3d(xy.x(), xy.y(), ground.HeightAt(xy)));
  }
}

}  // namespace

}  // namespace pgff::sim::internal

namespace pgff::sim {

World BuildCampusWorld(const WorldParams& params, Rng& rng) {
  using namespace internal;
  WorldStreams streams(rng, "campus");
  Rng& layout = streams.layout;
  const double length_m = params.route_length_m > 0.0 ? params.route_length_m : DefaultRouteLength("campus");
  const double pitch = layout.Uniform(42.0, 50.0), street = layout.Uniform(10.0, 13.0);
  const StreetGrid grid = MakeStreetGrid(kBlocks, kBlocks, pitch, pitch, street, street, kSidewalkM, layout);
  const HeightGrid ground = MakeOutdoorGround(grid.Extent().Grown(15.0), params, layout);
  const HeightFunction ground_z = [&](const Eigen::Vector2d& xy) { return ground.HeightAt(xy); };

  const int symmetry = static_cast<int>(layout.UniformIndex(8));
  const Eigen::Vector2i offset(1 + static_cast<int>(layout.UniformIndex(kBlocks - 3)),
                               1 + static_cast<int>(layout.UniformIndex(kBlocks - 3)));
  std::vector<Eigen::Vector2i> nodes;
  for (const auto& n : kCanonicalRoute)
    nodes.push_back(offset + Symmetry(Eigen::Vector2i(n[0], n[1]), symmetry));
  const SampledRoute route =
      GridRoute(grid, {1, 1}, {kBlocks - 1, kBlocks - 1}, length_m, params, params.vehicle_mode ? 8.0 : 5.0,
                layout, streams.stops, ground_z, nodes);

  World world;
  world.name = "campus";
  const BlockTemplate block = MakeBlockTemplate(pitch - street, layout);
  for (int bx = 0; bx < kBlocks; ++bx) {
    for (int by = 0; by < kBlocks; ++by) AddBlock(block, grid.Block(bx, by).Center(), ground, world.mesh);
  }
  AddLandmarks(grid, block, nodes, params.campus_num_landmarks, ground, world.mesh, layout);
  AddGround(world.mesh, ground, [&](const Eigen::Vector2d& xy) { return StreetGroundMaterial(grid, xy); });
  world.route = route.waypoints;
  world.segments = route.segments;
  FinishWorld(world, params, ground_z, streams);
  return world;
}

}  // namespace pgff::sim

// The open world: a street grid with buildings, a plaza and a park, street trees, poles, parked cars and
// uneven ground; the route follows street centre lines.
#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "worlds_internal.h"

namespace pgff::sim::internal {

namespace {

constexpr double kRouteClearanceM = 1.5;

// Street trees, lamp poles and parked cars along one road edge a -> b; `outward` points to the sidewalk.
void FurnishStreetSide(OutdoorPlacer& placer, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& outward, Rng& rng) {
  const double length = (b - a).norm();
  if (length < 4.0) return;
  const Eigen::Vector2d dir = (b - a) / length;
  const double yaw = std::atan2(dir.y(), dir.x());
  for (double t = rng.Uniform(0.0, 6.0); t < length - 2.5; t += 6.0) {
    if (rng.Uniform() < 0.3) {
      const double heading = yaw + (rng.Uniform() < 0.5 ? 0.0 : M_PI) + rng.Uniform(-0.04, 0.04);
      placer.AddCar(a + dir * t - outward * 1.2, heading, rng);
    }
  }
  const double tree_spacing = rng.Uniform(8.0, 14.0);
  for (double t = rng.Uniform(1.0, tree_spacing); t < length - 1.0; t += tree_spacing) {
    if (rng.Uniform() < 0.25) continue;  // gaps where a tree is missing
    placer.AddTree(a + dir * (t + rng.Uniform(-0.8, 0.8)) + outward * 1.5, rng);
  }
  const double pole_spacing = rng.Uniform(25.0, 40.0);
  for (double t = rng.Uniform(2.0, pole_spacing); t < length - 2.0; t += pole_spacing) {
    placer.AddPole(a + dir * t + outward * 0.5, -outward, rng);
  }
}

void FurnishStreets(const StreetGrid& g, OutdoorPlacer& placer, Rng& rng) {
  const double keep_off = 3.0;  // nothing in or right next to intersections
  for (std::size_t i = 0; i < g.x_m.size(); ++i) {
    for (std::size_t j = 0; j + 1 < g.y_m.size(); ++j) {
      const double y0 = g.y_m[j] + 0.5 * g.y_width_m[j] + keep_off,
                   y1 = g.y_m[j + 1] - 0.5 * g.y_width_m[j + 1] - keep_off;
      for (double s : {-1.0, 1.0}) {
        const double x = g.x_m[i] + s * 0.5 * g.x_width_m[i];
        FurnishStreetSide(placer, {x, y0}, {x, y1}, {s, 0.0}, rng);
      }
    }
  }
  for (std::size_t j = 0; j < g.y_m.size(); ++j) {
    for (std::size_t i = 0; i + 1 < g.x_m.size(); ++i) {
      const double x0 = g.x_m[i] + 0.5 * g.x_width_m[i] + keep_off,
                   x1 = g.x_m[i + 1] - 0.5 * g.x_width_m[i + 1] - keep_off;
      for (double s : {-1.0, 1.0}) {
        const double y = g.y_m[j] + s * 0.5 * g.y_width_m[j];
        FurnishStreetSide(placer, {x0, y}, {x1, y}, {0.0, s}, rng);
      }
    }
  }
}

// Lots of a block, each with a building of its own style, some left as car parks.
void BuildBlock(const Footprint& block, double sidewalk_m, OutdoorPlacer& placer, Rng& rng,
                std::vector<Footprint>& paved) {
  const Footprint zone = block.Grown(-(sidewalk_m + rng.Uniform(0.5, 4.0)));
  if (zone.Size().minCoeff() < 8.0) return;
  const int kx = std::max(1, static_cast<int>(std::round(zone.Size().x() / rng.Uniform(18.0, 32.0))));
  const int ky = std::max(1, static_cast<int>(std::round(zone.Size().y() / rng.Uniform(18.0, 32.0))));
  const Eigen::Vector2d lot_size = zone.Size().cwiseQuotient(Eigen::Vector2d(kx, ky));
  for (int a = 0; a < kx; ++a) {
    for (int b = 0; b < ky; ++b) {
      const Eigen::Vector2d lo = zone.min_xy + lot_size.cwiseProduct(Eigen::Vector2d(a, b));
      const Footprint lot{lo, lo + lot_size};
      if (rng.Uniform() < 0.12) {
        placer.AddCarPark(lot, rng);
        paved.push_back(lot);
        continue;
      }
      const BuildingStyle style = DrawBuildingStyle(rng);
      const double height = style.storey_m * static_cast<double>(2 + rng.UniformIndex(7));
      placer.AddBuildingIfFree(lot.Grown(-rng.Uniform(1.0, 3.0)), height, style, 0.5);
    }
  }
  placer.Scatter(block.Grown(-sidewalk_m), 1.5, 0.0, 0.0, rng);  // trees on the lawns left over
}

void BuildPlaza(const Footprint& block, double sidewalk_m, OutdoorPlacer& placer, TriangleMesh& mesh,
                Rng& rng) {
  const Footprint inner = block.Grown(-sidewalk_m);
  if (rng.Uniform() < 0.6) {
    const Eigen::Vector2d c = inner.Center();
    const double radius = rng.Uniform(2.5, 4.0);
    const Footprint f = Footprint::Around(c, radius, radius);
    if (placer.IsFree(f, 0.5)) {
      const double z = placer.ground().MinHeightIn(f.min_xy, f.max_xy);
      AddVerticalCylinder(mesh, Eigen::Vector3d(c.x(), c.y(), z - 0.3), radius, 0.9, 24, kMatConcrete);
      AddVerticalCylinder(mesh, Eigen::Vector3d(c.x(), c.y(), z + 0.5), 0.4, 1.5, 12, kMatConcrete);
      placer.Occupy(f);
    }
  }
  placer.Scatter(inner, 3.0, 3.0, 1.0, rng);
}

StreetGrid MakeOpenGrid(double route_length_m, Rng& rng) {
  // Enough inner intersections that the walk can reach its length without repeating much.
  const int blocks = std::clamp(2 + static_cast<int>(std::ceil(std::sqrt(route_length_m / 52.0))), 4, 8);
  return MakeStreetGrid(blocks, blocks, 40.0, 65.0, 10.0, 16.0, rng.Uniform(3.0, 5.0), rng);
}

// Buildings on most blocks, one plaza, one park; returns the paved areas (plaza, car parks).
std::vector<Footprint> FurnishBlocks(const StreetGrid& grid, OutdoorPlacer& placer, TriangleMesh& mesh,
                                     Rng& rng) {
  const int num_blocks = grid.NumBlocksX() * grid.NumBlocksY();
  std::vector<Footprint> paved;
  const int plaza = static_cast<int>(rng.UniformIndex(num_blocks));
  const int park = (plaza + 1 + static_cast<int>(rng.UniformIndex(num_blocks - 1))) % num_blocks;
  for (int b = 0; b < num_blocks; ++b) {
    const Footprint block = grid.Block(b % grid.NumBlocksX(), b / grid.NumBlocksX());
    if (b == plaza) {
      BuildPlaza(block, grid.sidewalk_m, placer, mesh, rng);
      paved.push_back(block);
    } else if (b == park) {
      placer.Scatter(block.Grown(-grid.sidewalk_m), 8.0, 1.5, 0.5, rng);
    } else {
      BuildBlock(block, grid.sidewalk_m, placer, rng, paved);
    }
  }
  return paved;
}

}  // namespace

}  // namespace pgff::sim::internal

namespace pgff::sim {

World BuildOpenWorld(const WorldParams& params, Rng& rng) {
  using namespace internal;
  WorldStreams streams(rng, "open");
  Rng& layout = streams.layout;
  const double length_m = params.route_length_m > 0.0 ? params.route_length_m : DefaultRouteLength("open");
  const StreetGrid grid = MakeOpenGrid(length_m, layout);
  const HeightGrid ground = MakeOutdoorGround(grid.Extent().Grown(15.0), params, layout);
  const HeightFunction ground_z = [&](const Eigen::Vector2d& xy) { return ground.HeightAt(xy); };

  // The outer streets stay off the route so that everything it passes has buildings on both sides.
  const Eigen::Vector2i lo(1, 1), hi(grid.NumBlocksX() - 1, grid.NumBlocksY() - 1);
  std::vector<Eigen::Vector2i> nodes = {
      {1 + static_cast<int>(layout.UniformIndex(hi.x())), 1 + static_cast<int>(layout.UniformIndex(hi.y()))}};
  SampledRoute route = GridRoute(grid, lo, hi, length_m, params, params.vehicle_mode ? 8.0 : 4.0, layout,
                                 streams.stops, ground_z, nodes);

  World world;
  world.name = "open";
  OutdoorPlacer placer(world.mesh, ground, route.waypoints, kRouteClearanceM + 0.2);
  const std::vector<Footprint> paved = FurnishBlocks(grid, placer, world.mesh, layout);
  FurnishStreets(grid, placer, layout);  // after the buildings, which would not fit around tree crowns
  AddGround(world.mesh, ground, [&](const Eigen::Vector2d& xy) -> int {
    const int street = StreetGroundMaterial(grid, xy);
    for (const Footprint& f : paved) {
      if (street == kMatGrass && f.Contains(xy)) return kMatConcrete;
    }
    return street;
  });
  world.route = std::move(route.waypoints);
  world.segments = std::move(route.segments);
  FinishWorld(world, params, ground_z, streams);
  return world;
}

}  // namespace pgff::sim

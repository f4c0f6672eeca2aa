// The realism layer on whole worlds (issue 20): clutter_level 0 is the ideal world of before, level 1
// adds its elements deterministically, formations move rigidly, and the dynamic share of every frame is
// written to dynamic_gt.csv as the ScanTruth counts it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "mesh_bytes.h"
#include "pgff/loaders/sim_writer.h"
#include "pgff/sim/mesh_builder.h"
#include "pgff/sim/sequence.h"
#include "pgff/sim/worlds.h"

namespace pgff::sim {
namespace {

namespace fs = std::filesystem;

using test::Fnv1a;
std::string PlyBytes(const TriangleMesh& mesh) { return test::MeshPlyBytes(mesh); }

SimulationParams Params(const std::string& world, int clutter_level) {
  SimulationParams p;
  p.world = world;
  p.seed = 7;
  p.duration_s = 0.3;
  p.world_params.num_dynamic = 3;
  p.world_params.clutter_level = clutter_level;
  return p;
}

// FNV-1a of world.ply as `pgff simulate --world KIND --duration 0.3 --dynamic 3 --seed 7` wrote it before
// the realism layer existed (commit bca8d9f).
TEST(RealismWorldTest, ClutterLevelZeroIsTheIdealWorldOfBefore) {
  const std::map<std::string, std::uint64_t> before = {{"corridor", 0xa35f485dfcc0d748ULL},
                                                       {"open", 0x1d584979dcc9d22cULL},
                                                       {"mixed", 0x9925dd79949d0eb7ULL},
                                                       {"campus", 0x8e2a5d96cc6610beULL}};
  for (const auto& [kind, hash] : before) {
    const SequenceSimulator simulator(Params(kind, 0));
    EXPECT_EQ(Fnv1a(PlyBytes(simulator.world().mesh)), hash) << kind;
    for (const Material& m : simulator.world().materials) EXPECT_TRUE(m.Opaque()) << kind << " " << m.name;
  }
}

std::size_t CountMaterial(const TriangleMesh& mesh, int material) {
  return static_cast<std::size_t>(std::count(mesh.triangle_material.begin(), mesh.triangle_material.end(), material));
}

TEST(RealismWorldTest, LevelOneAddsScatterersGlassOpticsAndACrowdDeterministically) {
  WorldParams params;
  params.clutter_level = 1;
  Rng rng_a(21), rng_b(21), rng_ideal(21);
  const World a = BuildWorld("open", params, rng_a);
  const World b = BuildWorld("open", params, rng_b);
  const World ideal = BuildWorld("open", WorldParams{}, rng_ideal);
  EXPECT_EQ(PlyBytes(a.mesh), PlyBytes(b.mesh)) << "same seed, same bytes";
  ASSERT_EQ(a.dynamic_objects.size(), b.dynamic_objects.size());
  for (std::size_t i = 0; i < a.dynamic_objects.size(); ++i) {
    EXPECT_EQ(a.dynamic_objects[i].path_world, b.dynamic_objects[i].path_world);
    EXPECT_EQ(a.dynamic_objects[i].phase_m, b.dynamic_objects[i].phase_m);
  }
  // Foliage is leaves now: many more triangles, none sharing a vertex (no closed crown surface left).
  EXPECT_GT(CountMaterial(a.mesh, kMatFoliage), 3 * CountMaterial(ideal.mesh, kMatFoliage));  // 4.9x (seed 21)
  std::map<int, int> uses;
  for (std::size_t t = 0; t < a.mesh.triangles.size(); ++t) {
    if (a.mesh.triangle_material[t] != kMatFoliage) continue;
    for (int k = 0; k < 3; ++k) ++uses[a.mesh.triangles[t][k]];
  }
  for (const auto& [vertex, count] : uses) ASSERT_EQ(count, 1) << "foliage vertex " << vertex;
  EXPECT_GT(CountMaterial(a.mesh, kMatGrass), CountMaterial(ideal.mesh, kMatGrass) + 1000) << "grass tufts";
  EXPECT_GT(CountMaterial(a.mesh, kMatRubber), CountMaterial(ideal.mesh, kMatRubber)) << "bicycles, car tyres";
  EXPECT_FLOAT_EQ(a.materials[kMatGlass].transmission, static_cast<float>(params.glass_transmission));
  EXPECT_FLOAT_EQ(a.materials[kMatGlass].specular, static_cast<float>(params.glass_specular));
  // The crowd: people-shaped meshes (limbs, torso, head), about target x 2 per metre of route.
  const double expected = 2.0 * params.crowd_dynamic_fraction * RouteLength(a.route);
  EXPECT_GT(a.dynamic_objects.size(), 0.8 * expected);
  EXPECT_GT(a.dynamic_objects.front().mesh_object.NumTriangles(), 100u);
}

Eigen::Vector3d Position(const DynamicObject& o, double t) {
  return o.T_world_object(t).topRightCorner<3, 1>();
}

TEST(RealismWorldTest, FormationMembersKeepFixedOffsetsAndOneHeading) {
  WorldParams params;
  params.clutter_level = 1;
  params.formation_share = 1.0;
  params.formation_size = 4;
  params.clutter_density = 0.2;
  Rng rng(5);
  const World world = BuildWorld("open", params, rng);
  // Members of a formation share speed and phase (worlds_crowd.cc); group them by that.
  std::map<std::pair<double, double>, std::vector<const DynamicObject*>> groups;
  for (const DynamicObject& o : world.dynamic_objects) groups[{o.speed_mps, o.phase_m}].push_back(&o);
  int formations = 0;
  for (const auto& [key, members] : groups) {
    if (members.size() < 2) continue;
    ++formations;
    EXPECT_EQ(members.size(), 4u);
    const DynamicObject& leader = *members[0];
    for (std::size_t m = 1; m < members.size(); ++m) {
      const Eigen::Vector3d offset0 = Position(*members[m], 0.0) - Position(leader, 0.0);
      EXPECT_GT(offset0.norm(), 0.5);
      for (const double t : {1.3, 7.9, 23.4, 61.0}) {
        EXPECT_LT((Position(*members[m], t) - Position(leader, t) - offset0).norm(), 1e-6) << "t " << t;
        const Eigen::Matrix3d R_rel = leader.T_world_object(t).topLeftCorner<3, 3>().transpose() *
                                      members[m]->T_world_object(t).topLeftCorner<3, 3>();
        EXPECT_LT((R_rel - Eigen::Matrix3d::Identity()).norm(), 1e-9);
      }
    }
  }
  EXPECT_GE(formations, 2);
}

std::vector<std::size_t> FramesCsvColumn(const fs::path& path, const std::string& name) {
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  std::stringstream hs(header);
  std::string field;
  int column = -1;
  for (int k = 0; std::getline(hs, field, ','); ++k) {
    if (field == name) column = k;
  }
  EXPECT_GE(column, 0) << name << " in " << header;
  std::vector<std::size_t> values;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    for (int k = 0; std::getline(ls, field, ','); ++k) {
      if (k == column) values.push_back(std::stoull(field));
    }
  }
  return values;
}

TEST(RealismWorldTest, DynamicGtCsvRecordsTheDynamicCountOfEveryFrame) {
  SimulationParams p = Params("open", 1);
  p.duration_s = 1.0;
  p.world_params.crowd_dynamic_fraction = 0.1;
  p.world_params.clutter_density = 0.3;
  const fs::path dir = fs::temp_directory_path() / "pgff_realism_frames";
  fs::remove_all(dir);
  {
    SequenceSimulator writer_sim(p);
    loaders::WriteSimulation(writer_sim, dir, loaders::SimWriteOptions{});
  }
  SequenceSimulator simulator(p);
  const std::vector<std::size_t> recorded = FramesCsvColumn(dir / "dynamic_gt.csv", "num_dynamic");
  ASSERT_EQ(recorded.size(), simulator.NumFrames());
  std::size_t total = 0;
  for (std::size_t i = 0; i < simulator.NumFrames(); ++i) {
    ScanTruth truth;
    simulator.SimulateFrame(i, &truth);
    const auto count = static_cast<std::size_t>(std::count(truth.dynamic.begin(), truth.dynamic.end(), 1));
    EXPECT_EQ(recorded[i], count) << "frame " << i;
    total += count;
  }
  EXPECT_GT(total, 0u) << "the crowd is seen";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pgff::sim

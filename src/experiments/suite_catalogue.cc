// The suites themselves (suite.h says what each holds and why): paper-sim on kilometre routes and
// degenerate stretches (issue 20), its held-out variant, ideal (issue 9's paper-sim, for regression), quick.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pgff/common/error.h"
#include "pgff/common/rng.h"
#include "pgff/experiments/suite.h"

namespace pgff::experiments {

namespace fs = std::filesystem;

namespace {

constexpr const char* kHeldOutSuffix = ":held-out";
constexpr double kPaperRouteM = 1000.0;    // VBR's routes: ~0.9 km corridors, ~1 km open, ~0.9 km mixed
constexpr double kCampusRouteM = 2000.0;   // long enough for many revisits of the aliased streets
constexpr const char* kRealism = "realistic";  // the error levels of issue 19 (see suite.h)

// paper-sim's realistic sequences: issue 19's error levels, and the seed's LiDAR unit's elevation error.
void MakeRealistic(SequenceSpec& s, std::uint64_t seed) {
  s.realism = kRealism;
  s.lidar_elevation_bias_deg = UnitElevationBiasDeg(seed);
}

SequenceSpec Walk(const std::string& world, std::uint64_t seed, double duration_s,
                  const std::string& suffix) {
  SequenceSpec s;
  s.name = fmt::format("{}-s{}{}", world, seed, suffix);
  s.type = world;
  s.world = world;
  s.seed = seed;
  s.duration_s = duration_s;
  return s;
}

// A drive along a KITTI ground-truth file, lined with a world's scenery (the simulator builds it along the
// path at vehicle scale).
SequenceSpec KittiDrive(const std::string& kitti_sequence, int first_pose, double duration_s,
                        const std::string& world, const fs::path& file) {
  SequenceSpec s;
  s.name = fmt::format("kitti{}-{}", kitti_sequence, world);
  s.type = "kitti";
  s.world = world;
  s.trajectory = file.string();
  s.trajectory_first_pose = first_pose;
  s.seed = 1;
  s.duration_s = duration_s;
  return s;
}

SequenceSpec Campus(std::uint64_t seed, double duration_s, bool vehicle_scale, const std::string& name) {
  SequenceSpec s;
  s.name = name;
  s.type = "campus";
  s.purpose = "loops";
  s.world = "campus";
  s.trajectory = "vehicle";
  s.vehicle_scale = vehicle_scale;
  s.seed = seed;
  s.duration_s = duration_s;
  return s;
}

// A whole route of the paper's length: name "<world>-1km[-v|-hh]-s<seed>".
SequenceSpec Route(const std::string& world, const std::string& trajectory, std::uint64_t seed) {
  SequenceSpec s = Walk(world, seed, 0.0, "");
  const std::string scale = trajectory == "vehicle" ? "-v" : trajectory == "handheld" ? "-hh" : "";
  s.name = fmt::format("{}-1km{}-s{}", world, scale, seed);
  s.trajectory = trajectory;
  s.vehicle_scale = trajectory == "vehicle";
  s.route_length_m = kPaperRouteM;
  MakeRealistic(s, seed);
  return s;
}

SequenceSpec Degenerate(const std::string& world, bool vehicle, std::uint64_t seed) {
  SequenceSpec s = Walk(world, seed, 0.0, "");
  s.name = fmt::format("{}{}-s{}", world, vehicle ? "-v" : "", seed);
  s.type = "degenerate";
  s.trajectory = vehicle ? "vehicle" : "walking";
  s.vehicle_scale = vehicle;
  MakeRealistic(s, seed);
  return s;
}

void AddKittiDrives(SuiteSpec& s, const fs::path& kitti_gt_dir) {
  struct Drive {
    const char* sequence;
    int first_pose;  // the car stands still here (a static IMU initialisation)
    double duration_s;
    const char* world;
  };
  for (const Drive& d : {Drive{"00", 544, 60.0, "open"}, Drive{"07", 664, 0.0, "mixed"}}) {
    const std::string sequence = d.sequence;
    const fs::path file = kitti_gt_dir / (sequence + ".txt");
    if (!kitti_gt_dir.empty() && fs::is_regular_file(file)) {
      s.sequences.push_back(KittiDrive(sequence, d.first_pose, d.duration_s, d.world, file));
    } else {
      s.notes.push_back(
          fmt::format("KITTI {} drive skipped: no ground truth at {}", sequence,
                      kitti_gt_dir.empty() ? std::string("(no shared data folder)") : file.string()));
    }
  }
}

SuiteSpec Ideal(const fs::path& kitti_gt_dir) {
  SuiteSpec s;
  s.name = "ideal";
  s.runs = 5;
  for (const char* world : {"corridor", "open", "mixed"}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) s.sequences.push_back(Walk(world, seed, 60.0, ""));
  }
  AddKittiDrives(s, kitti_gt_dir);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    s.sequences.push_back(Campus(seed, 0.0, false, fmt::format("campus-s{}", seed)));
  }
  s.loop_odometry_method = "pgff";
  s.methods = MethodCatalogue(s.loop_odometry_method);
  s.report_sequence = "corridor-s1";
  return s;
}

// seeds: TrainingSeeds() or HeldOutSeeds(); the degenerate stretches run on the first of them only.
SuiteSpec PaperSim(const fs::path& kitti_gt_dir, const std::vector<std::uint64_t>& seeds) {
  SuiteSpec s;
  s.name = "paper-sim";
  s.runs = 5;
  for (const auto& [world, trajectory] : {std::pair{"corridor", "walking"}, std::pair{"open", "vehicle"},
                                          std::pair{"mixed", "handheld"}}) {
    for (std::uint64_t seed : seeds) s.sequences.push_back(Route(world, trajectory, seed));
  }
  s.sequences.push_back(Degenerate("tunnel", false, seeds.front()));
  s.sequences.push_back(Degenerate("tunnel", true, seeds.front()));
  s.sequences.push_back(Degenerate("field", false, seeds.front()));
  s.sequences.push_back(Degenerate("bays", false, seeds.front()));
  AddKittiDrives(s, kitti_gt_dir);
  for (std::uint64_t seed : seeds) {
    SequenceSpec campus = Campus(seed, 0.0, true, fmt::format("campus-2km-v-s{}", seed));
    campus.route_length_m = kCampusRouteM;
    MakeRealistic(campus, seed);
    s.sequences.push_back(campus);
  }
  s.loop_odometry_method = "pgff";
  s.methods = MethodCatalogue(s.loop_odometry_method);
  s.report_sequence = Route("corridor", "walking", seeds.front()).name;
  return s;
}

SuiteSpec Quick() {
  SuiteSpec s;
  s.name = "quick";
  s.runs = 2;
  for (const char* world : {"corridor", "open", "mixed"}) s.sequences.push_back(Walk(world, 1, 15.0, "-15s"));
  SequenceSpec tunnel = Degenerate("tunnel", true, 1);
  tunnel.name = "tunnel-v-s1-20s";
  tunnel.duration_s = 20.0;
  tunnel.realism = "ideal";
  s.sequences.push_back(tunnel);
  s.sequences.push_back(Campus(1, 65.0, true, "campus-v1-65s"));
  s.loop_odometry_method = "uniform";
  for (const MethodSpec& m : MethodCatalogue(s.loop_odometry_method)) {
    if (m.name == "uniform" || m.name == "pgff" || m.purpose == "loops") s.methods.push_back(m);
  }
  s.report_sequence = "corridor-s1-15s";
  return s;
}

}  // namespace

double UnitElevationBiasDeg(std::uint64_t seed) {
  // KITTI's HDL-64E reads every beam 0.205 deg off (IMLS-SLAM, ICRA 2018; CT-ICP and KISS-ICP correct
  // it), the only unit whose common elevation error is published. Each simulated unit draws a magnitude
  // of 0.25-0.75x that (0.05-0.15 deg) and a sign. Not KITTI's full size: with 0.22 deg the 1 km corridor
  // walk loses its axis after 350 m (ATE 16 m over 397 m), where VBR's FAST-LIO2 corridors keep 0.11 % of
  // the path and ours keep 0.11-0.13 % with 0-0.15 deg (docs/RESULTS.md, "The elevation error on the
  // kilometre routes").
  constexpr std::uint64_t kStream = 0x656c65766269ULL;  // "elevbi"
  Rng rng = Rng(seed).Split(kStream);
  const double magnitude_deg = rng.Uniform(0.25, 0.75) * 0.205;
  return rng.Uniform() < 0.5 ? -magnitude_deg : magnitude_deg;
}

std::vector<std::string> SuiteNames() {
  return {"paper-sim", std::string("paper-sim") + kHeldOutSuffix, "ideal", "quick"};
}

std::vector<std::uint64_t> TrainingSeeds() {
  return {1, 2, 3};
}

std::vector<std::uint64_t> HeldOutSeeds() {
  return {101, 102, 103, 104, 105};
}

SuiteSpec MakeSuite(const std::string& name, const fs::path& kitti_gt_dir) {
  if (name == "paper-sim") return PaperSim(kitti_gt_dir, TrainingSeeds());
  if (name == std::string("paper-sim") + kHeldOutSuffix) {
    SuiteSpec s = PaperSim(kitti_gt_dir, HeldOutSeeds());
    s.name = name;
    return s;
  }
  if (name == "ideal") return Ideal(kitti_gt_dir);
  if (name == "quick") return Quick();
  throw InputError(
      fmt::format("--suite: unknown suite '{}' (allowed: {})", name, fmt::join(SuiteNames(), ", ")));
}

}  // namespace pgff::experiments

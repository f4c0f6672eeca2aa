#include "pgff/experiments/bench_sequences.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <optional>

#include "pgff/app/progress.h"
#include "pgff/common/error.h"
#include "pgff/common/version.h"
#include "pgff/loaders/sim_writer.h"
#include "pgff/sim/sequence.h"

namespace pgff::experiments {

namespace fs = std::filesystem;

namespace {

fs::path ParamsFile(const fs::path& dir) {
  return dir.parent_path() / (dir.filename().string() + ".params.json");
}

// SequenceSpec::trajectory: walking | vehicle, else a poses file (a suite has no "auto" motion).
std::optional<sim::MotionKind> SuiteMotion(const std::string& trajectory) {
  const std::optional<sim::MotionKind> motion = ParseSpelling<sim::MotionKind>(trajectory);
  return motion == sim::MotionKind::kAuto ? std::nullopt : motion;
}

// The poses file the simulator follows: the suite's file, or its lines from trajectory_first_pose on
// (written next to the sequence).
fs::path PosesFile(const SequenceSpec& s, const fs::path& dir) {
  if (s.trajectory_first_pose <= 0) return s.trajectory;
  const fs::path trimmed = dir.parent_path() / (dir.filename().string() + ".poses.txt");
  fs::create_directories(dir.parent_path());
  std::ifstream in(s.trajectory);
  std::ofstream out(trimmed);
  std::string line;
  for (int k = 0; std::getline(in, line); ++k) {
    if (k >= s.trajectory_first_pose) out << line << '\n';
  }
  if (!out) throw RuntimeError(fmt::format("{}: cannot write", trimmed.string()));
  return trimmed;
}

sim::SimulationParams SimulationParamsOf(const SequenceSpec& s, const fs::path& dir, int threads) {
  sim::SimulationParams p;
  p.world = s.world;
  p.sensor = s.sensor;
  p.imu_preset = s.imu;
  p.duration_s = s.duration_s;
  p.seed = s.seed;
  p.world_params.vehicle_mode = s.vehicle_scale;
  // Issue 20 (wip/routes): route length and realism.
  p.world_params.route_length_m = s.route_length_m;
  p.lidar_elevation_bias_deg = s.lidar_elevation_bias_deg;
  // Realism (issues 19 and 20): "ideal" is the simulator before them (today's sequences, for regression);
  // "realistic" adds the cluttered worlds and every sensor and platform error, drawn per seed.
  if (s.realism == "realistic") {
    p.world_params.clutter_level = 1;
  } else if (s.realism == "ideal") {
    p.imu_errors = sim::ImuErrorParams::Off();
    p.platform_errors = sim::PlatformErrorParams::Off();
    sim::SensorErrorSwitches& lidar = p.lidar.errors;  // constant range noise and dropout, as before
    lidar.beam_offsets = lidar.range_noise = lidar.mixed_pixels = lidar.intensity_model = false;
    lidar.timestamp_jitter = false;
  } else {
    throw InputError(fmt::format("sequence {}: realism must be ideal or realistic (got '{}')", s.name, s.realism));
  }
  if (const std::optional<sim::MotionKind> motion = SuiteMotion(s.trajectory)) {
    p.motion = *motion;
  } else {
    p.trajectory_file =
        PosesFile(s, dir).string();  // `pgff simulate --trajectory FILE`: the scale follows it
  }
  p.lidar.threads = threads;
  return p;
}

}  // namespace

nlohmann::json SequenceParams(const SequenceSpec& spec) {
  nlohmann::json j = ToJson(spec);
  j.erase("name");
  j.erase("type");
  j.erase("purpose");
  j["generator"] = fmt::format("pgff {}", VersionString());
  if (!SuiteMotion(spec.trajectory)) {
    std::error_code ec;
    const auto bytes = fs::file_size(spec.trajectory, ec);
    j["trajectory_file_bytes"] = ec ? -1 : static_cast<long long>(bytes);
  }
  return j;
}

bool SequenceReady(const fs::path& dir, const nlohmann::json& params) {
  std::ifstream in(ParamsFile(dir));
  if (!in || !fs::is_regular_file(dir / "manifest.json")) return false;
  const nlohmann::json stored = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return stored == params;
}

void GenerateSequence(const SequenceSpec& spec, const fs::path& dir, const nlohmann::json& params,
                      int threads, bool quiet) {
  fs::remove(ParamsFile(dir));
  fs::remove_all(dir);
  if (!SuiteMotion(spec.trajectory) && !fs::is_regular_file(spec.trajectory))
    throw InputError(fmt::format("{}: trajectory file not found", spec.trajectory));
  sim::SequenceSimulator simulator(SimulationParamsOf(spec, dir, threads));
  ProgressOptions progress_options;
  progress_options.enabled = !quiet;
  ProgressReporter progress("bench: simulate " + spec.name, simulator.NumFrames(), progress_options);
  loaders::SimWriteOptions write_options;
  write_options.generator = fmt::format("pgff {} bench", VersionString());
  loaders::WriteSimulation(simulator, dir, write_options,
                           [&progress](std::size_t done) { progress.Update(done); });
  progress.Finish();
  std::ofstream out(ParamsFile(dir));
  out << params.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  if (!out) throw RuntimeError(fmt::format("{}: cannot write", ParamsFile(dir).string()));
}

void RemoveSequence(const fs::path& dir) {
  fs::remove(ParamsFile(dir));  // first: a half-removed sequence is never taken for a complete one
  fs::remove_all(dir);
}

std::size_t SequenceFrames(const fs::path& dir, const SequenceSpec& spec) {
  std::ifstream in(dir / "manifest.json");
  if (in) {
    const nlohmann::json m = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (m.is_object() && m.contains("num_frames")) return m["num_frames"].get<std::size_t>();
  }
  constexpr std::size_t kWholeCampusRouteFrames = 3619;  // --world campus --trajectory vehicle, seed 1
  if (spec.duration_s > 0) return static_cast<std::size_t>(std::lround(spec.duration_s * 10.0));
  if (spec.route_length_m > 0) {  // whole route at the scale's cruise speed (8 or 1.4 m/s), plus stops
    const double speed_mps = spec.vehicle_scale ? 8.0 : 1.4;
    return static_cast<std::size_t>(std::lround((spec.route_length_m / speed_mps + 15.0) * 10.0));
  }
  return kWholeCampusRouteFrames;
}

}  // namespace pgff::experiments

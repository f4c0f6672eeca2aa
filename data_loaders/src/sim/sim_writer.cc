#include "pgff/loaders/sim_writer.h"

#include <algorithm>
#include <fstream>

#include "pgff/common/error.h"

#include <fmt/format.h>

#include <memory>

#include "pgff/common/trajectory_io.h"
#include "pgff/loaders/kitti_export.h"
#include "pgff/loaders/nclt_export.h"
#include "pgff/loaders/sim_format.h"
#include "pgff/sim/mesh_builder.h"
#include "sim/sim_truth_json.h"
#include "sim/sim_lidar_errors.h"  // issue 19 (wip/lidarerr)

namespace pgff::loaders {

namespace {

nlohmann::json MakeManifest(const sim::SequenceSimulator& simulator, const SimWriteOptions& options,
                            std::size_t total_points) {
  const sim::SimulationParams& p = simulator.params();
  nlohmann::json m;
  m["generator"] = options.generator;
  m["world"] = p.world;
  m["lidar_model"] = p.sensor;
  m["scan_rate_hz"] = simulator.lidar_model().scan_rate_hz;
  m["range_noise_std_m"] = p.noise ? simulator.lidar_model().range_noise_std_m : 0.0;
  const sim::ImuPreset& imu = simulator.imu_preset();
  m["imu"] = {{"preset", p.imu_preset},
              {"rate_hz", p.imu_rate_hz},
              {"gyro_noise_density", imu.gyro_noise_density},
              {"accel_noise_density", imu.accel_noise_density},
              {"gyro_bias_random_walk", imu.gyro_bias_random_walk},
              {"accel_bias_random_walk", imu.accel_bias_random_walk},
              {"gravity_mps2", 9.81}};
  m["seed"] = p.seed;
  m["world_seed"] = p.world_seed;
  m["route_start_m"] = p.route_start_m;
  m["route_reverse"] = p.route_reverse;
  m["noise"] = p.noise;
  m["motion"] = std::string(Spelling(p.motion));
  if (!p.trajectory_file.empty()) m["trajectory_file"] = p.trajectory_file;
  m["vehicle_scale"] = simulator.vehicle();
  m["dynamic_objects"] = simulator.world().dynamic_objects.size();
  m["start_stamp_ns"] = p.start_stamp_ns;
  m["total_points"] = total_points;
  const Eigen::Matrix4d T = p.T_imu_lidar().matrix();
  std::vector<double> rows;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) rows.push_back(T(r, c));
  }
  m["T_imu_lidar"] = rows;
  nlohmann::json segments = nlohmann::json::array();
  for (const auto& s : simulator.SegmentsAsFrames()) {
    segments.push_back({{"label", s.label}, {"first_frame", s.first}, {"last_frame", s.last}});
  }
  m["segments"] = segments;
  // --- realism of the world (issue 20); absent for the ideal worlds (clutter_level 0) ---
  const sim::WorldParams& w = p.world_params;
  if (w.clutter_level >= 1) {
    m["realism"] = {{"clutter_level", w.clutter_level},
                    {"clutter_density", w.clutter_density},
                    {"surface_roughness_m", w.surface_roughness_m},
                    {"glass_transmission", w.glass_transmission},
                    {"glass_specular", w.glass_specular},
                    {"crowd_dynamic_fraction", w.crowd_dynamic_fraction},
                    {"formation_size", w.formation_size},
                    {"formation_share", w.formation_share},
                    {"dynamic_share_per_frame", "dynamic_gt.csv num_dynamic / num_points"}};
    if (w.clutter_level >= 2 || w.leaf_scale > 0.0) m["realism"]["leaf_scale"] = w.leaf_scale;
  }
  m[kPlatformErrorsKey] = PlatformErrorsJson(simulator);
  m["lidar_errors"] = LidarErrorsJson(simulator);  // issue 19 (wip/lidarerr): the LiDAR unit's truth
  return m;
}

std::vector<Eigen::Matrix<double, 6, 1>> StackBiases(const sim::SynthesizedImu& imu) {
  std::vector<Eigen::Matrix<double, 6, 1>> biases(imu.samples.size());
  for (std::size_t k = 0; k < imu.samples.size(); ++k)
    biases[k] << imu.gyro_bias_rad_s[k], imu.accel_bias_mps2[k];
  return biases;
}

}  // namespace

SimWriteSummary WriteSimulation(sim::SequenceSimulator& simulator, const std::filesystem::path& dir,
                                const SimWriteOptions& options,
                                const std::function<void(std::size_t)>& on_frame) {
  SimFormatWriter writer(dir);
  std::unique_ptr<KittiExportWriter> kitti;
  if (options.export_kitti) {
    kitti = std::make_unique<KittiExportWriter>(dir / "kitti", simulator.params().T_imu_lidar());
  }
  std::unique_ptr<NcltExportWriter> nclt;
  if (options.export_nclt)
    nclt = std::make_unique<NcltExportWriter>(dir / "nclt", simulator.params().T_imu_lidar());
  std::unique_ptr<LogExportWriter> log;
  if (options.export_log) {
    const bool mcap = *options.export_log == LogExportFormat::kMcap;
    log = std::make_unique<LogExportWriter>(dir / (mcap ? "log.mcap" : "log.bag"), *options.export_log,
                                            simulator.params().T_imu_lidar());
    log->SetImu(simulator.imu().samples);
  }
  sim::WriteMeshPly((dir / "world.ply").string(), simulator.world().mesh);
  const Trajectory gt = simulator.GroundTruthAtScanEnds();
  pgff::WriteTum(dir / "gt_scan_end_tum.txt", gt);
  pgff::WriteTum(dir / "gt_imu_rate_tum.txt", simulator.GroundTruthAtImuRate());
  writer.WriteImu(simulator.imu().samples, StackBiases(simulator.imu()));
  writer.WriteLoops(simulator.TrueRevisits());
  SimWriteSummary summary;
  // Per-frame dynamic share (issue 20), a truth file beside frames.csv, whose header readers check exactly.
  std::ofstream dynamic_csv(dir / "dynamic_gt.csv");
  dynamic_csv << "index,num_points,num_dynamic\n";
  for (std::size_t i = 0; i < simulator.NumFrames(); ++i) {
    sim::ScanTruth truth;
    const Scan scan = simulator.SimulateFrame(i, &truth);
    writer.WriteFrame(i, scan, truth.dynamic);
    dynamic_csv << i << ',' << scan.Size() << ','
                << std::count(truth.dynamic.begin(), truth.dynamic.end(), std::uint8_t{1}) << '\n';
    if (kitti) kitti->WriteFrame(i, scan, gt.poses[i]);
    if (nclt) nclt->WriteFrame(scan);
    if (log) log->WriteFrame(scan);
    summary.points += scan.Size();
    if (on_frame) on_frame(i + 1);
  }
  if (kitti) {
    kitti->WriteImu(simulator.imu().samples);
    kitti->Finish();
  }
  if (nclt) {
    nclt->WriteImu(simulator.imu().samples);
    nclt->WriteGroundTruth(simulator.GroundTruthAtImuRate());
    summary.nclt_dropped_points = nclt->dropped_points();
  }
  if (log) {
    log->WriteGroundTruth(simulator.GroundTruthAtImuRate());
    log->Close();
  }
  if (!dynamic_csv.flush()) throw RuntimeError(fmt::format("{}: write failed", (dir / "dynamic_gt.csv").string()));
  writer.Finish(MakeManifest(simulator, options, summary.points));
  summary.frames = simulator.NumFrames();
  summary.path_length_m = gt.PathLengthM();
  return summary;
}

}  // namespace pgff::loaders

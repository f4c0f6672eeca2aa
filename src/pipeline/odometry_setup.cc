#include "pgff/pipeline/odometry_setup.h"

#include <cmath>

#include "pgff/common/rng.h"
#include "pgff/features/pgff_weighting.h"
#include "pgff/lie/se3.h"

namespace pgff {

LioParams MakeLioParams(const PgffConfig& c) {
  LioParams p;
  p.imu = c.imu;
  p.preprocess = c.preprocess;
  p.map = c.local_map;
  p.iekf = c.iekf;
  p.gnc = c.gnc;
  p.use_gnc = c.run.method == OdometryMethod::kGnc || c.run.method == OdometryMethod::kPgffGnc;
  p.motion_model = c.motion_model;
  p.blind_m = c.sensor.blind_m;
  p.max_range_m = c.sensor.max_range_m;
  return p;
}

Eigen::Isometry3d ConfigExtrinsic(const SensorParams& s) {
  return lie::PoseFromTranslationRollPitchYawDeg(s.t_imu_lidar_m, s.rpy_imu_lidar_deg);
}

std::unique_ptr<PointWeighting> MakeWeighting(const PgffConfig& config) {
  if (config.run.method != OdometryMethod::kPgff && config.run.method != OdometryMethod::kPgffGnc)
    return nullptr;
  const std::uint64_t seed = Rng(static_cast<std::uint64_t>(config.run.seed)).Split(0x9FF).NextU64();
  return std::make_unique<PgffWeighting>(config.surprise, config.consensus, seed, config.degeneracy);
}

MappingSessionParams MakeSessionParams(const PgffConfig& c) {
  MappingSessionParams p;
  p.keyframes = c.keyframes;
  p.pose_graph = c.pose_graph;
  p.global_map = c.global_map;
  p.loop.scan_context = c.scan_context;
  p.loop.verification = c.loop_verification;
  p.loop.hypotheses = c.hypotheses;
  p.loop.place_recognition = c.place_recognition;
  p.loop.std_descriptor = c.std_descriptor;
  return p;
}

}  // namespace pgff

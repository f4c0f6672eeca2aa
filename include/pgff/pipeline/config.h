// The whole resolved configuration of a run: one section per module (DESIGN.md 1.2). Layering:
// built-in defaults <- sensor preset (--preset) <- config file (--config) <- command-line flags.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "pgff/common/params.h"
#include "pgff/common/sensor_params.h"
#include "pgff/eval/drift_covariance.h"
#include "pgff/features/params.h"
#include "pgff/graph/params.h"
#include "pgff/imu/params.h"
#include "pgff/loop/params.h"
#include "pgff/loop/std_params.h"
#include "pgff/map/params.h"
#include "pgff/mapping/params.h"
#include "pgff/odometry/motion_model.h"
#include "pgff/odometry/params.h"

namespace pgff {

/// Point weighting of the odometry: PGFF, uniform (FAST-LIO2-equivalent), GNC, or PGFF with GNC.
enum class OdometryMethod { kPgff, kUniform, kGnc, kPgffGnc };
inline constexpr EnumSpelling<OdometryMethod> kOdometryMethodSpellings[] = {
    {OdometryMethod::kPgff, "pgff"},
    {OdometryMethod::kUniform, "uniform"},
    {OdometryMethod::kGnc, "gnc"},
    {OdometryMethod::kPgffGnc, "pgff-gnc"},
};
constexpr auto Spellings(OdometryMethod) {
  return std::span(kOdometryMethodSpellings);
}

/// Whether the IMU is used; auto = lidar-inertial when the source has an IMU (DESIGN.md 3).
enum class RunMode { kAuto, kLidarInertial, kLidarOnly };
inline constexpr EnumSpelling<RunMode> kRunModeSpellings[] = {
    {RunMode::kAuto, "auto"},
    {RunMode::kLidarInertial, "lidar-inertial"},
    {RunMode::kLidarOnly, "lidar-only"},
};
constexpr auto Spellings(RunMode) {
  return std::span(kRunModeSpellings);
}

/// Run-level choices that are not a module's.
struct RunParams {
  OdometryMethod method = OdometryMethod::kPgff;  ///< pgff | uniform | gnc | pgff-gnc
  RunMode mode = RunMode::kAuto;                  ///< auto | lidar-inertial | lidar-only
  int seed = 1;                      ///< the one seed of the run (DESIGN.md 1.4)
  int threads = 0;                   ///< worker threads (0: all cores); results do not depend on it

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("method", method, "", "pgff|uniform|gnc|pgff-gnc");
    v("mode", mode, "", "auto|lidar-inertial|lidar-only (auto: lidar-inertial when there is an IMU)");
    v("seed", seed, "", "random seed");
    v("threads", threads, "", "worker threads, 0 = all cores (outputs do not depend on it)");
  }
};

struct PgffConfig {
  RunParams run;
  SensorParams sensor;
  ImuParams imu;
  PreprocessParams preprocess;
  LocalMapParams local_map;
  IekfParams iekf;
  GncParams gnc;
  MotionModelParams motion_model;
  SurpriseParams surprise;
  ConsensusParams consensus;
  DegeneracyParams degeneracy;  ///< issue 22: degeneracy-aware information of the pgff methods
  ScanContextParams scan_context;
  LoopVerificationParams loop_verification;
  HypothesisParams hypotheses;
  KeyframeParams keyframes;
  PoseGraphParams pose_graph;
  GlobalMapParams global_map;
  eval::DriftModelParams drift_model;
  // Loop place recognition (issue 21): the front end (--loop-descriptor) and the STD parameters.
  PlaceRecognitionParams place_recognition;
  StdParams std_descriptor;

  /// Calls v(section_name, section_struct) for every section, in dump order.
  template <class V>
  void VisitSections(V&& v) {
    v("run", run);
    v("sensor", sensor);
    v("imu", imu);
    v("preprocess", preprocess);
    v("local_map", local_map);
    v("iekf", iekf);
    v("gnc", gnc);
    v("motion_model", motion_model);
    v("surprise", surprise);
    v("consensus", consensus);
    v("degeneracy", degeneracy);
    v("scan_context", scan_context);
    v("loop_verification", loop_verification);
    v("hypotheses", hypotheses);
    v("keyframes", keyframes);
    v("pose_graph", pose_graph);
    v("global_map", global_map);
    v("drift_model", drift_model);
    v("place_recognition", place_recognition);
    v("std_descriptor", std_descriptor);
  }

  /// Every problem of every section as "section.field: what is wrong".
  ValidationErrors Validate() const;
};

}  // namespace pgff

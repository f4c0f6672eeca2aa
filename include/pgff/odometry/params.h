// Preprocessing, the iterated EKF update (eqs 25/26) and GNC reweighting (Yang et al. 2020).
#pragma once

#include <span>

#include "pgff/common/params.h"

namespace pgff {

/// Per-point motion compensation; auto = imu when per-point time exists.
enum class DeskewMode { kAuto, kImu, kNone };
inline constexpr EnumSpelling<DeskewMode> kDeskewModeSpellings[] = {
    {DeskewMode::kAuto, "auto"},
    {DeskewMode::kImu, "imu"},
    {DeskewMode::kNone, "none"},
};
constexpr auto Spellings(DeskewMode) {
  return std::span(kDeskewModeSpellings);
}

/// What scans without per-point time get.
enum class MissingTimePolicy { kAzimuth, kNone };
inline constexpr EnumSpelling<MissingTimePolicy> kMissingTimePolicySpellings[] = {
    {MissingTimePolicy::kAzimuth, "azimuth"},
    {MissingTimePolicy::kNone, "none"},
};
constexpr auto Spellings(MissingTimePolicy) {
  return std::span(kMissingTimePolicySpellings);
}

/// The non-convex loss GNC graduates towards (Yang et al. 2020).
enum class GncLoss { kTls, kGemanMcClure };
inline constexpr EnumSpelling<GncLoss> kGncLossSpellings[] = {
    {GncLoss::kTls, "tls"},
    {GncLoss::kGemanMcClure, "geman-mcclure"},
};
constexpr auto Spellings(GncLoss) {
  return std::span(kGncLossSpellings);
}

struct PreprocessParams {
  double voxel_size_m = 0.5;      ///< registration downsampling (FAST-LIO2 filter_size_surf)
  int point_stride = 1;           ///< keep every n-th point before downsampling (FAST-LIO2 point_filter_num)
  DeskewMode deskew = DeskewMode::kAuto;  ///< auto | imu | none; auto = imu when per-point time exists
  /// azimuth | none: per-point time for scans without it (KITTI, bin folders): `pgff run` asks the loader
  /// to synthesize it from the azimuth (loaders::LoaderOptions::synthesize_point_time) or leaves it out.
  MissingTimePolicy missing_time = MissingTimePolicy::kAzimuth;
  /// Added to every point's elevation angle in the LiDAR frame before anything else reads the scan
  /// (CorrectElevation). A unit whose beams all read the same angle off bends the ground into a cone:
  /// KITTI's HDL-64E reads 0.205-0.22 deg low (IMLS-SLAM, ICRA 2018; KISS-ICP and CT-ICP add 0.205 deg),
  /// so `0.205` there. 0 (the default) leaves the points untouched.
  double elevation_correction_deg = 0.0;

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("voxel_size_m", voxel_size_m, "m", "voxel size of the registration downsampling");
    v("point_stride", point_stride, "", "keep every n-th raw point");
    v("deskew", deskew, "", "auto|imu|none");
    v("missing_time", missing_time, "", "azimuth|none: what to do for scans without per-point time");
    v("elevation_correction_deg", elevation_correction_deg, "deg",
      "added to every point's elevation (KITTI's HDL-64E: 0.205)");
  }
};

struct IekfParams {
  int max_iterations = 4;             ///< maximum measurement updates per frame
  double convergence_eps = 1e-3;      ///< stop when every error-state component changes less than this
  double plane_threshold_m = 0.1;     ///< plane fit rejected if a neighbour is farther than this from it
  double point_noise_std_m = 0.0316;  ///< sqrt(LASER_POINT_COV = 0.001 m^2): Omega_i = 1 / sigma^2
  double max_residual_range_factor = 9.0;  ///< accept |r| < sqrt(range)/factor (FAST-LIO2's test)

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("max_iterations", max_iterations, "", "maximum IEKF iterations per frame");
    v("convergence_eps", convergence_eps, "", "state-change convergence threshold");
    v("plane_threshold_m", plane_threshold_m, "m", "plane validity threshold");
    v("point_noise_std_m", point_noise_std_m, "m", "point-to-plane measurement noise (Omega_i = 1/sigma^2)");
    v("max_residual_range_factor", max_residual_range_factor, "", "residual gate |r| < sqrt(range)/factor");
  }
};

struct GncParams {
  GncLoss loss = GncLoss::kTls;       ///< tls | geman-mcclure
  /// c-bar: inlier residual bound. 0.15 m, not 0.1 (3 sigma of point_noise_std_m): on the realistic
  /// sensor (range noise, beam elevation error) 0.1 m cut the few points that hold a corridor's axis and
  /// the estimate slid 6.4 m along it (held-out corridor seed 103, docs/RESULTS.md "GNC's noise bound").
  /// Chosen on the training corridors (paper-sim seeds 1-3, 120 s: mean ATE 0.100 / 0.094 / 0.094 m at
  /// 0.1 / 0.15 / 0.2) and ideal corridor walks (0.0068 / 0.0078 / 0.0088 m).
  double noise_bound_m = 0.15;
  /// Growth of the bound with the point's range r: c_k = sqrt(c-bar^2 + (this * r)^2) (0 = one bound for
  /// every point, Yang et al.'s). A beam's angular errors (elevation, azimuth, divergence) move a point by
  /// a share of its range, so a far point's inlier residual is larger than a near one's: 0.003 (0.17 deg)
  /// gives 0.16 m at 20 m and 0.23 m at 60 m. With one 0.15 m bound GNC diverged on a held-out open drive
  /// whose unit reads 0.14 deg low (17.3 m ATE against uniform's 0.36 m). Chosen on the training routes
  /// (paper-sim seeds 1-3, corridor and open, 120 s, mean ATE): 0.1635 m with one 0.15 m bound, 0.1528 m
  /// with one 0.3 m bound, 0.1532 m with 0.15 m + 0.003 / m; the last is the best in corridors (0.0930
  /// against 0.0953 m) and keeps near points at 0.15 m (docs/RESULTS.md, tenth session).
  double noise_bound_per_range = 0.003;
  double mu_step = 1.4;               ///< factor by which mu moves towards the non-convex loss per iteration
  int max_steps = 10;                 ///< GNC steps (each one IEKF iteration)
  /// The information guard (pgff's addition; 0 = off, the literal GNC of Yang et al.). In every
  /// direction of the pose where the GNC-weighted information keeps less than this share of the
  /// information the same residuals carry unweighted, the unweighted normal equations replace the
  /// weighted ones (GuardWeakDirections in gnc.h). Along a corridor's axis or an open road the few points
  /// that hold the weak direction have the largest residuals; GNC cut them and the estimate slid.
  double guard_min_retained = 0.5;

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("loss", loss, "", "tls|geman-mcclure");
    v("noise_bound_m", noise_bound_m, "m", "inlier residual bound c-bar");
    v("noise_bound_per_range", noise_bound_per_range, "m/m",
      "growth of the inlier bound with range: c_k = sqrt(c^2 + (this * range)^2)");
    v("mu_step", mu_step, "", "GNC continuation factor");
    v("max_steps", max_steps, "", "maximum GNC steps");
    v("guard_min_retained", guard_min_retained, "",
      "directions keeping less of their information under GNC weights fall back to unweighted (0 = off)");
  }
};

}  // namespace pgff

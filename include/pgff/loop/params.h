// Loop closure: Scan Context place recognition, verification, and the multi-hypothesis manager of
// section 3.4 (eqs 20-24; Table 1 values).
#pragma once

#include <span>

#include "pgff/common/params.h"

namespace pgff {

/// Registration of a loop candidate (Open3D).
enum class RegistrationMethod { kGicp, kIcp };
inline constexpr EnumSpelling<RegistrationMethod> kRegistrationMethodSpellings[] = {
    {RegistrationMethod::kGicp, "gicp"},
    {RegistrationMethod::kIcp, "icp"},
};
constexpr auto Spellings(RegistrationMethod) {
  return std::span(kRegistrationMethodSpellings);
}

/// When a loop hypothesis is committed: deferred (eqs 20-24), at creation, or never.
enum class LoopMode { kDeferred, kImmediate, kOff };
inline constexpr EnumSpelling<LoopMode> kLoopModeSpellings[] = {
    {LoopMode::kDeferred, "deferred"},
    {LoopMode::kImmediate, "immediate"},
    {LoopMode::kOff, "off"},
};
constexpr auto Spellings(LoopMode) {
  return std::span(kLoopModeSpellings);
}

/// Per-point likelihood of eq 21's residuals (evidence.h): the literal Gaussian against a uniform null,
/// or the robust inlier/chance mixture calibrated on training sequences.
enum class EvidenceModel { kPaper, kMixture };
inline constexpr EnumSpelling<EvidenceModel> kEvidenceModelSpellings[] = {
    {EvidenceModel::kPaper, "paper"},
    {EvidenceModel::kMixture, "mixture"},
};
constexpr auto Spellings(EvidenceModel) {
  return std::span(kEvidenceModelSpellings);
}

struct ScanContextParams {
  int num_rings = 20;                 ///< radial bins (Kim and Kim 2018)
  int num_sectors = 60;               ///< azimuthal bins
  double max_radius_m = 80.0;         ///< descriptor range
  int num_candidates = 10;            ///< ring-key k-NN candidates checked per query
  int exclude_recent_keyframes = 50;  ///< keyframes too recent to be loop candidates
  double tau_init = 0.7;              ///< Table 1: hypothesis creation threshold on similarity in [0, 1]
  /// Added to point heights (gravity-aligned body frame, z up, origin at the body) so that ground bins are
  /// positive and an empty bin (0) differs from a bin at z = 0; Kim and Kim add the sensor height.
  double height_offset_m = 2.0;

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("num_rings", num_rings, "", "Scan Context radial bins");
    v("num_sectors", num_sectors, "", "Scan Context azimuthal bins");
    v("max_radius_m", max_radius_m, "m", "Scan Context maximum radius");
    v("num_candidates", num_candidates, "", "ring-key candidates per query");
    v("exclude_recent_keyframes", exclude_recent_keyframes, "keyframes", "recent keyframes excluded");
    v("tau_init", tau_init, "", "tau_init: similarity needed to create a hypothesis");
    v("height_offset_m", height_offset_m, "m", "added to point heights so ground bins are positive");
  }
};

struct LoopVerificationParams {
  RegistrationMethod method = RegistrationMethod::kGicp;  ///< gicp | icp (Open3D)
  double max_correspondence_m = 0.6;  ///< fine-stage correspondence distance (fitness and RMSE use it)
  double min_fitness = 0.5;           ///< share of query points with a correspondence needed to pass
  double max_rmse_m = 0.35;         ///< inlier RMSE allowed (point-to-point, bounded by max_correspondence_m)
  int submap_radius_keyframes = 5;  ///< keyframes either side of the match in the target submap
  /// First registration stage (the Scan Context guess has no translation).
  double coarse_correspondence_m = 3.0;
  int max_iterations = 30;       ///< iterations per registration stage
  double voxel_size_m = 0.5;     ///< query and submap are voxel downsampled to this before registration
  double normal_radius_m = 1.0;  ///< neighbourhood of normals (k <= 20; GICP covariances come from them)
  int max_verifications = 3;     ///< candidates registered per keyframe (best similarity first)
  /// Loop edge information = information_scale x GICP's residual-calibrated Hessian (GicpInformation):
  /// the share of correspondences that are independent observations. Neighbouring voxel points on one
  /// surface share their deskew and map errors, so the Hessian of N points overstates the information.
  /// Calibrated on the simulated campus (seed 1, 120 s, 15 true loops): 0.016 makes the median claimed
  /// translation sigma match the loop edges' median error against ground truth (4.9 mm).
  double information_scale = 0.016;
  /// A further factor on the rotation block: the Hessian's rotation part is the more overconfident (same
  /// calibration: the median rotation error 0.10 deg was 15 times the claimed sigma at 0.1 / 1).
  double rotation_information_scale = 0.027;
  /// Odometry gate (a pgff addition; the paper has none, 0 turns it off): a loop may move the query
  /// keyframe from where odometry puts it relative to the match by at most
  /// max(odometry_gate_min_m, odometry_gate_fraction * path travelled between the two keyframes).
  /// Candidates whose odometry positions are farther apart than that plus odometry_gate_place_radius_m
  /// are not registered at all. Measured need: on the aliased campus (identical blocks, 180-degree
  /// symmetric), every loop committed without the gate was 43-87 m wrong while odometry drifted < 0.1 m.
  double odometry_gate_fraction = 0.05;
  double odometry_gate_min_m = 3.0;
  double odometry_gate_place_radius_m = 10.0;  ///< how far apart two scans of one place can be taken
  /// The same for rotation: at most max(odometry_gate_min_deg, odometry_gate_deg_per_100m * path / 100 m).
  /// (The two wrong commits left by the translation gate on the campus were 180 degrees off.)
  double odometry_gate_min_deg = 5.0;
  double odometry_gate_deg_per_100m = 5.0;

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("method", method, "", "gicp|icp");
    v("max_correspondence_m", max_correspondence_m, "m", "registration correspondence distance");
    v("min_fitness", min_fitness, "", "minimum registration fitness");
    v("max_rmse_m", max_rmse_m, "m", "maximum inlier RMSE");
    v("submap_radius_keyframes", submap_radius_keyframes, "keyframes", "submap half-width around the match");
    v("coarse_correspondence_m", coarse_correspondence_m, "m", "correspondence distance of the coarse stage");
    v("max_iterations", max_iterations, "", "registration iterations per stage");
    v("voxel_size_m", voxel_size_m, "m", "voxel size of query and submap before registration");
    v("normal_radius_m", normal_radius_m, "m", "radius of normal and covariance estimation");
    v("max_verifications", max_verifications, "", "candidates registered per keyframe");
    v("information_scale", information_scale, "",
      "loop edge information = this x GICP's residual-calibrated Hessian (independent share of points)");
    v("rotation_information_scale", rotation_information_scale, "",
      "further factor on the loop edge information's rotation block");
    v("odometry_gate_fraction", odometry_gate_fraction, "",
      "loop correction allowed per metre travelled between the keyframes (0: no odometry gate)");
    v("odometry_gate_min_m", odometry_gate_min_m, "m", "smallest loop correction always allowed");
    v("odometry_gate_place_radius_m", odometry_gate_place_radius_m, "m",
      "scans of one place are at most this far apart (odometry pre-gate)");
    v("odometry_gate_min_deg", odometry_gate_min_deg, "deg", "smallest loop rotation correction always allowed");
    v("odometry_gate_deg_per_100m", odometry_gate_deg_per_100m, "deg",
      "loop rotation correction allowed per 100 m travelled between the keyframes");
  }
};

struct HypothesisParams {
  LoopMode mode = LoopMode::kDeferred;  ///< deferred | immediate | off
  double tau_commit = 50.0;       ///< Table 1: posterior ratio needed to commit (eq 23)
  double tau_reject = 0.01;       ///< Table 1: posterior below which a hypothesis is rejected (eq 24)
  int h_max = 20;                 ///< Table 1: maximum active hypotheses
  /// T_max (open in the paper). 100 frames = 10 s at 10 Hz: the paper's mean time to commit (47 frames)
  /// plus two standard deviations (2 x 23 frames).
  int t_max_frames = 100;

  // Prior of a new hypothesis (open in the paper): P(h_new) = clamp(prior_scale * similarity * fitness,
  // prior_min, 0.9); the existing hypotheses and the null h_0 give up that mass in proportion.
  double prior_scale = 0.5;
  double prior_min = 0.05;
  /// Odometry prior on T_rel (deferred mode only; 0 turns it off): the prior above is multiplied by
  /// exp(-d^2 / 2 sigma^2), d = how far the hypothesis moves the query keyframe from where odometry puts it
  /// relative to the match, sigma = max(prior_odometry_min_m, prior_odometry_drift_fraction * path between
  /// the two keyframes). A hypothesis whose prior falls below tau_reject is rejected at creation. Why: on
  /// the campus an alias one block away fits the residuals exactly as well as the true loop (evidence.h);
  /// only the odometry tells them apart. 0.03 is about 5x the campus odometry's drift (0.63 % on the
  /// training seed 1), the soft form of loop_verification's odometry gate.
  double prior_odometry_drift_fraction = 0.03;
  double prior_odometry_min_m = 3.0;
  // A new hypothesis that places the query keyframe within these of an active one is a duplicate (the same
  // loop event seen again); it is logged as rejected instead of competing with its twin under eq 23.
  double duplicate_distance_m = 2.0;
  double duplicate_angle_deg = 10.0;
  // A candidate is not even registered when an active hypothesis already places the query keyframe within
  // this of the candidate's match keyframe (it would be a duplicate; saves the registration).
  double skip_verification_distance_m = 5.0;

  // Evidence of eq 21 (evidence.h explains both models).
  EvidenceModel evidence_model = EvidenceModel::kMixture;  ///< paper | mixture
  int evidence_points = 500;  ///< points of the current scan used per frame (strided subsample)
  // sigma_r, the two shares and the weight are fitted on the training campus runs (seeds 1-3, 70 s,
  // vehicle, gate off; 4 true and 434 false hypotheses labelled against ground truth, 2.7 M residuals):
  // maximum likelihood of the mixture on the true hypotheses' residuals (sigma 0.060 m, share 0.87) and on
  // the false ones' at that sigma (share 0.70); the weight is the per-point variance of the log ratio over
  // the variance of its per-frame mean (16-21 on true and one-block-alias hypotheses, 31-61 on rotated
  // aliases; the lower end taken). Before (uncalibrated): 0.15 m, 0.8, 0.4, 1.
  double evidence_sigma_m = 0.06;         ///< sigma_r of the inlier Gaussian on the residual
  double evidence_outlier_range_m = 1.5;  ///< uniform outlier range; points farther from the map say nothing
  double evidence_plane_max_distance_m =
      0.5;                                 ///< nearest map point closer than this: point-to-plane residual
  double evidence_inlier_fraction = 0.87;  ///< share of inliers expected under a true hypothesis
  double evidence_chance_fraction = 0.70;  ///< share of chance inliers under the null (ground, generic walls)
  double evidence_weight = 20.0;           ///< effective independent observations per frame (tempering)
  double evidence_footprint_m = 12.0;     ///< empty old map this near an old keyframe counts as an outlier
  double evidence_region_radius_m =
      30.0;                              ///< evidence only when the hypothesised pose is this near the match
  int evidence_min_covered_points = 30;  ///< fewer points near the old map: no evidence this frame

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("mode", mode, "", "deferred|immediate|off");
    v("tau_commit", tau_commit, "", "tau_commit: commitment posterior ratio (eq 23)");
    v("tau_reject", tau_reject, "", "tau_reject: rejection posterior (eq 24)");
    v("h_max", h_max, "", "H_max: maximum active hypotheses");
    v("t_max_frames", t_max_frames, "frames", "T_max: hypothesis age limit");
    v("prior_scale", prior_scale, "", "prior of a new hypothesis = prior_scale * similarity * fitness");
    v("prior_min", prior_min, "", "smallest prior of a new hypothesis");
    v("prior_odometry_drift_fraction", prior_odometry_drift_fraction, "",
      "odometry prior sigma per metre between the keyframes (deferred only; 0: no odometry prior)");
    v("prior_odometry_min_m", prior_odometry_min_m, "m", "smallest sigma of the odometry prior");
    v("duplicate_distance_m", duplicate_distance_m, "m", "placement distance of a duplicate hypothesis");
    v("duplicate_angle_deg", duplicate_angle_deg, "deg", "placement angle of a duplicate hypothesis");
    v("skip_verification_distance_m", skip_verification_distance_m, "m",
      "no registration when an active hypothesis places the query this near the match");
    v("evidence_model", evidence_model, "", "paper|mixture: per-point likelihood of eq 21");
    v("evidence_points", evidence_points, "", "scan points used for evidence per frame");
    v("evidence_sigma_m", evidence_sigma_m, "m", "sigma_r of the inlier residual Gaussian (eq 21)");
    v("evidence_outlier_range_m", evidence_outlier_range_m, "m", "uniform outlier range and coverage radius");
    v("evidence_plane_max_distance_m", evidence_plane_max_distance_m, "m",
      "point-to-plane residual when the nearest map point is this close");
    v("evidence_inlier_fraction", evidence_inlier_fraction, "", "inlier share under a true hypothesis");
    v("evidence_chance_fraction", evidence_chance_fraction, "", "chance inlier share under the null h_0");
    v("evidence_weight", evidence_weight, "", "effective independent observations per frame");
    v("evidence_footprint_m", evidence_footprint_m, "m",
      "empty old map this near an old keyframe is an outlier");
    v("evidence_region_radius_m", evidence_region_radius_m, "m",
      "evidence only this near the match keyframe");
    v("evidence_min_covered_points", evidence_min_covered_points, "", "points near the old map needed");
  }
};

}  // namespace pgff

// Loop closure: Scan Context place recognition, verification, and the multi-hypothesis manager of
// section 3.4 (eqs 20-24; Table 1 values).
#pragma once

#include <string>

#include "pgff/common/params.h"

namespace pgff {

struct ScanContextParams {
  int num_rings = 20;                ///< radial bins (Kim and Kim 2018)
  int num_sectors = 60;              ///< azimuthal bins
  double max_radius_m = 80.0;        ///< descriptor range
  int num_candidates = 10;           ///< ring-key k-NN candidates checked per query
  int exclude_recent_keyframes = 50; ///< keyframes too recent to be loop candidates
  double tau_init = 0.7;             ///< Table 1: hypothesis creation threshold on similarity in [0, 1]

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("num_rings", num_rings, "", "Scan Context radial bins");
    v("num_sectors", num_sectors, "", "Scan Context azimuthal bins");
    v("max_radius_m", max_radius_m, "m", "Scan Context maximum radius");
    v("num_candidates", num_candidates, "", "ring-key candidates per query");
    v("exclude_recent_keyframes", exclude_recent_keyframes, "keyframes", "recent keyframes excluded");
    v("tau_init", tau_init, "", "tau_init: similarity needed to create a hypothesis");
  }
};

struct LoopVerificationParams {
  std::string method = "gicp";        ///< gicp | icp (Open3D)
  double max_correspondence_m = 1.0;  ///< registration correspondence distance
  double min_fitness = 0.3;           ///< share of points with a correspondence needed to pass
  double max_rmse_m = 0.3;            ///< inlier RMSE allowed
  int submap_radius_keyframes = 5;    ///< keyframes either side of the match in the target submap

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("method", method, "", "gicp|icp");
    v("max_correspondence_m", max_correspondence_m, "m", "registration correspondence distance");
    v("min_fitness", min_fitness, "", "minimum registration fitness");
    v("max_rmse_m", max_rmse_m, "m", "maximum inlier RMSE");
    v("submap_radius_keyframes", submap_radius_keyframes, "keyframes", "submap half-width around the match");
  }
};

struct HypothesisParams {
  std::string mode = "deferred";     ///< deferred | immediate | off
  double tau_commit = 50.0;          ///< Table 1: posterior ratio needed to commit (eq 23)
  double tau_reject = 0.01;          ///< Table 1: posterior below which a hypothesis is rejected (eq 24)
  int h_max = 20;                    ///< Table 1: maximum active hypotheses
  int t_max_frames = 100;            ///< hypotheses older than this are expired (open; provisional)

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("mode", mode, "", "deferred|immediate|off");
    v("tau_commit", tau_commit, "", "tau_commit: commitment posterior ratio (eq 23)");
    v("tau_reject", tau_reject, "", "tau_reject: rejection posterior (eq 24)");
    v("h_max", h_max, "", "H_max: maximum active hypotheses");
    v("t_max_frames", t_max_frames, "frames", "T_max: hypothesis age limit");
  }
};

}  // namespace pgff

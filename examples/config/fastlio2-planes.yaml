# FAST-LIO2's own point-to-plane model (laserMapping.cpp: NUM_MATCH_POINTS 5, esti_plane without a
# line test), for comparisons against the published estimator. pgff's defaults (knn 10 and the line test,
# include/pgff/map/params.h) measured better on the simulated sequences; use this file with --config to
# reproduce FAST-LIO2's behaviour.
local_map:
  knn: 5
  min_plane_spread_ratio: 0.0

# GNC as Yang, Antonante, Tzoumas and Carlone (RA-L 2020) define it, for comparisons: one inlier bound for
# every point and no information guard (pgff's two additions, include/pgff/odometry/params.h GncParams).
# Use it with --method gnc or pgff-gnc and --config. On held-out realistic 120 s routes it let the estimate
# slide (open drive seed 102: 17.3 m ATE against uniform's 0.36 m, where the default GNC has 0.48 m):
# docs/RESULTS.md, "Tenth session".
gnc:
  noise_bound_per_range: 0
  guard_min_retained: 0

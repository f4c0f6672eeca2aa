# The PGFF weighting with the paper's own optimisation (section 3.6.2: "we cache geometric descriptors ...
# and update incrementally as map points are added or removed"), and the consensus on one correspondence
# per point; use it with --config. The surprise's eq-3 covariance comes from the odometry map's points in
# the 3 x 3 x 3 map voxels around each point at the prior pose, with descriptors, eq-9 means and S cached
# per map block (include/pgff/features/surprise_map.h); every particle measures the plane met at the prior
# (consensus.correspondence_at_prior). Neither is the paper's literal computation. Speed and accuracy
# against the default: docs/RESULTS.md, "Issue 22, speed part, third round".
surprise:
  neighbourhood: "map"
consensus:
  correspondence_at_prior: true

# The PGFF weighting computed as the paper's equations read literally, for comparisons and the ablation
# tables; use it with --config. Eq 3's covariance from the k = 20 nearest points of the scan itself (a
# search per scan point) instead of the default's descriptors cached in the map (section 3.6.2), and eq 12's
# distance searched for every particle instead of measured to the plane each point meets at the prior
# pose. About 5.5 ms of weighting per HDL-32E frame and 12 ms per HDL-64E frame against the default's
# 1.35 and 2.6 ms (bench_odometry BM_OdometryFrame, one thread), and 2 % lower ATE on average on five
# held-out sequences: docs/RESULTS.md, "Issue 22: the cached descriptors become the default".
surprise:
  neighbourhood: "knn"
consensus:
  correspondence_at_prior: false

# The paper's lightweight configuration (section 3.6.2: M = 30, a higher S_min, H_max = 10), for slower
# machines; use it with --config. The surprise keeps the default's descriptors cached in the map (the
# fastest neighbourhood; before they became the default this file chose the cells neighbourhood).
# Details: docs/RESULTS.md, "Speed and the cost of the PGFF weighting".
consensus:
  num_particles: 30
  m_min: 30
  m_max: 60
  s_min: 0.2
hypotheses:
  h_max: 10

#!/usr/bin/env python3
# test_merge_e2e's common-place rotation error (issue 24) at every sampling phase: the test takes every
# 10th frame of each session (frames 0, 10, 20, ...), and the simulated sessions' own attitude error has a
# 5-frame periodic part (RESULTS.md), so one phase can read high or low. For the sessions kept with
# PGFF_MERGE_E2E_DIR=DIR and a merge (default DIR/batch/merged), per campus pair and per offset 0-9
# (frames offset, offset+10, ...; pairs within 5 m by the truth, LiDAR frames as the test): places, rms and
# max angle (deg), and the angle of the mean error vector (the test's rigid part, to first order).
# With --own, each session's own trajectory (DIR/batch/sim<k>/trajectory_tum.txt) with the mean removed
# instead: the floor of a merge that only aligns the sessions rigidly.
#   scripts/merge_place_errors.py DIR [MERGED_DIR] [--own]
import json, math, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from merge_loop_errors import T, session_truth  # noqa: E402


def rotation_vector_deg(E):
    s = math.sqrt(max(1e-30, 1 - E.q[3] ** 2))
    sign = 1 if E.q[3] > 0 else -1
    return [E.q[i] / s * E.angle_deg() * sign for i in range(3)]


def exp_deg(v):
    angle = math.radians(math.sqrt(sum(x * x for x in v)))
    if angle < 1e-15:
        return T((0.0, 0.0, 0.0, 1.0), (0, 0, 0))
    s = math.sin(angle / 2) / math.radians(math.sqrt(sum(x * x for x in v)))
    return T(tuple(math.radians(x) * s for x in v) + (math.cos(angle / 2),), (0, 0, 0))


def mean_rotation(Rs):  # a few Gauss-Newton steps on SO(3), as tests/merge/alignment_error.cc
    M = Rs[0]
    for _ in range(5):
        w = [sum(rotation_vector_deg(M.inv() * R)[i] for R in Rs) / len(Rs) for i in range(3)]
        M = M * exp_deg(w)
    return M


def tum_rows(path):
    rows = []
    for line in open(path):
        if line.startswith('#') or not line.strip():
            continue
        v = [float(x) for x in line.split()]
        rows.append((round(v[0] * 1e3), T((v[4], v[5], v[6], v[7]), v[1:4])))
    return rows


def main():
    args = [a for a in sys.argv[1:] if a != '--own']
    own = '--own' in sys.argv
    root = args[0]
    merged = args[1] if len(args) > 1 else root + '/batch/merged'
    m = json.load(open(merged + '/merge.json'))
    sessions = {}
    for k in range(3):
        gt, ext = session_truth(root, k)
        path = root + '/batch/sim%d/trajectory_tum.txt' % k if own else merged + '/' + m['sessions'][k]['trajectory']
        # (estimate, truth) in the LiDAR frame; D = world-frame rotation error
        sessions[k] = [(P * ext[0], gt[t] * ext[1]) for t, P in tum_rows(path) if t in gt]
    summary = {}
    for offset in range(10):
        line = []
        for a, b in ((0, 1), (0, 2), (1, 2)):
            Es = []
            for Pa, Ga in sessions[a][offset::10]:
                for Pb, Gb in sessions[b][offset::10]:
                    if math.dist(Ga.t, Gb.t) <= 5.0:
                        Es.append((Pa * Ga.inv()).inv() * (Pb * Gb.inv()))  # D_a^T D_b
            n = len(Es)
            M = mean_rotation(Es)
            if own:
                Es = [M.inv() * E for E in Es]
            angles = [E.angle_deg() for E in Es]
            rms, worst = math.sqrt(sum(x * x for x in angles) / n), max(angles)
            summary.setdefault((a, b), []).append((rms, worst))
            line.append(f"{a}-{b}: {n} places, rms {rms:.3f} max {worst:.3f} mean {M.angle_deg():.3f}")
        print(f"offset {offset}: " + "; ".join(line))
    for (a, b), v in summary.items():
        print(f"{a}-{b} over the 10 offsets: mean rms {sum(x[0] for x in v) / 10:.3f}, mean max "
              f"{sum(x[1] for x in v) / 10:.3f}, largest max {max(x[1] for x in v):.3f} deg")


if __name__ == '__main__':
    main()

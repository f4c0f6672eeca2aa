#!/usr/bin/env python3
"""ATE split into its horizontal and vertical parts (issues 20 and 21).

Usage: scripts/axis_errors.py GT_TUM EST_TUM [--profile]

Pairs poses by stamp (rounded to 10 ms), aligns the estimate to the ground truth with a rigid SE(3)
fit on positions (Horn's quaternion method, as `pgff eval ate`'s Umeyama without scale), and prints the
RMSE of the whole error, of its horizontal (world x, y) and of its vertical (world z) part. --profile
also prints the vertical error along the path and its correlation with the true height (an error that
follows the terrain is the same at every visit of a place, one that drifts is not). Pure Python.
"""
import math
import sys


def load(path):
    poses = {}
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        f = line.split()
        poses[round(float(f[0]), 2)] = [float(v) for v in f[1:4]]
    return poses


def horn_rotation(P, Q, mp, mq):
    """Rotation R minimising sum |R (p - mp) - (q - mq)|^2 (Horn 1987): the top eigenvector of N."""
    S = [[0.0] * 3 for _ in range(3)]
    for p, q in zip(P, Q):
        for a in range(3):
            for b in range(3):
                S[a][b] += (p[a] - mp[a]) * (q[b] - mq[b])
    (sxx, sxy, sxz), (syx, syy, syz), (szx, szy, szz) = S
    N = [[sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
         [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
         [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
         [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz]]
    shift = sum(abs(v) for row in N for v in row)  # makes the top eigenvalue the largest in magnitude
    v = [1.0, 0.0, 0.0, 0.0]
    for _ in range(5000):
        w = [sum((N[i][j] + (shift if i == j else 0.0)) * v[j] for j in range(4)) for i in range(4)]
        norm = math.sqrt(sum(x * x for x in w))
        w = [x / norm for x in w]
        if max(abs(a - b) for a, b in zip(v, w)) < 1e-15:
            v = w
            break
        v = w
    q0, qx, qy, qz = v
    return [[q0 * q0 + qx * qx - qy * qy - qz * qz, 2 * (qx * qy - q0 * qz), 2 * (qx * qz + q0 * qy)],
            [2 * (qx * qy + q0 * qz), q0 * q0 - qx * qx + qy * qy - qz * qz, 2 * (qy * qz - q0 * qx)],
            [2 * (qx * qz - q0 * qy), 2 * (qy * qz + q0 * qx), q0 * q0 - qx * qx - qy * qy + qz * qz]]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    gt, est = load(sys.argv[1]), load(sys.argv[2])
    keys = sorted(set(gt) & set(est))
    if len(keys) < 3:
        sys.exit(f"{sys.argv[2]}: fewer than 3 poses share a stamp with {sys.argv[1]}")
    P, Q = [est[k] for k in keys], [gt[k] for k in keys]
    n = len(keys)
    mp = [sum(p[i] for p in P) / n for i in range(3)]
    mq = [sum(q[i] for q in Q) / n for i in range(3)]
    R = horn_rotation(P, Q, mp, mq)
    residuals = []
    for p, q in zip(P, Q):
        d = [p[i] - mp[i] for i in range(3)]
        residuals.append([sum(R[i][j] * d[j] for j in range(3)) + mq[i] - q[i] for i in range(3)])
    h = sum(r[0] ** 2 + r[1] ** 2 for r in residuals)
    v = sum(r[2] ** 2 for r in residuals)
    print(f"{sys.argv[2]}: {n} poses, ATE {math.sqrt((h + v) / n):.4f} m, horizontal {math.sqrt(h / n):.4f} m, "
          f"vertical {math.sqrt(v / n):.4f} m")
    if "--profile" in sys.argv[3:]:
        path, rows = 0.0, []
        for k, (q, r) in enumerate(zip(Q, residuals)):
            if k:
                path += math.dist(Q[k - 1][:2], q[:2])
            rows.append((path, q[2], r[2]))
        mz = sum(r[1] for r in rows) / n
        me = sum(r[2] for r in rows) / n
        cov = sum((r[1] - mz) * (r[2] - me) for r in rows)
        vz = sum((r[1] - mz) ** 2 for r in rows)
        ve = sum((r[2] - me) ** 2 for r in rows)
        if vz > 0 and ve > 0:
            print(f"  correlation of the vertical error with the true height: {cov / math.sqrt(vz * ve):.2f}")
        for k in range(0, n, max(1, n // 10)):
            print(f"  path {rows[k][0]:.0f} m: true z {rows[k][1]:.2f} m, vertical error {rows[k][2]:.3f} m")


if __name__ == "__main__":
    main()

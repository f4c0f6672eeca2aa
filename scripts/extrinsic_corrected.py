#!/usr/bin/env python3
"""Issue 20: how much of a run's local drift is the constant extrinsic error the filter does not estimate.

The filter is given the nominal T_imu_lidar N; the data were made with N E (E = the manifest's
platform_errors.T_nominal_true). Scan matching then places the LiDAR where it truly was, so the IMU pose it
reports is T_true N E N^-1: a constant right factor, which rotates every relative motion by E's rotation
(a 0.86 deg error turns a 100 m segment's translation by 1.5 m) but does not accumulate. This writes the
estimate with that factor removed, T_est N E^-1 N^-1, for `pgff eval rpe` / `pgff eval kitti`.
Usage: scripts/extrinsic_corrected.py SIM_DIR RUN_DIR OUT_TUM
"""
import json
import sys


def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def qrot(q, v):
    w, x, y, z = qmul(qmul(q, (0.0, *v)), (q[0], -q[1], -q[2], -q[3]))
    return (x, y, z)


def from_matrix(m):  # row-major 4x4 -> (quaternion wxyz, translation)
    r = [[m[4 * i + j] for j in range(3)] for i in range(3)]
    w = max(1e-12, (1.0 + r[0][0] + r[1][1] + r[2][2])) ** 0.5 / 2.0
    q = (w, (r[2][1] - r[1][2]) / (4 * w), (r[0][2] - r[2][0]) / (4 * w), (r[1][0] - r[0][1]) / (4 * w))
    return q, (m[3], m[7], m[11])


def compose(a, b):  # (q, t) * (q, t)
    qa, ta = a
    qb, tb = b
    rt = qrot(qa, tb)
    return qmul(qa, qb), tuple(ta[i] + rt[i] for i in range(3))


def inverse(a):
    q, t = a
    qi = (q[0], -q[1], -q[2], -q[3])
    rt = qrot(qi, t)
    return qi, tuple(-x for x in rt)


def main():
    sim_dir, run_dir, out = sys.argv[1:4]
    m = json.load(open(sim_dir + "/manifest.json"))
    nominal = from_matrix(m["T_imu_lidar"] if len(m["T_imu_lidar"]) == 16 else sum(m["T_imu_lidar"], []))
    error = from_matrix(m["platform_errors"]["T_nominal_true"])
    correction = compose(compose(nominal, inverse(error)), inverse(nominal))
    with open(run_dir + "/trajectory_tum.txt") as f, open(out, "w") as o:
        for line in f:
            if not line.strip() or line.startswith("#"):
                continue
            v = [float(x) for x in line.split()]
            pose = ((v[7], v[4], v[5], v[6]), (v[1], v[2], v[3]))
            q, t = compose(pose, correction)
            o.write(f"{line.split()[0]} {t[0]:.6f} {t[1]:.6f} {t[2]:.6f} {q[1]:.9f} {q[2]:.9f} {q[3]:.9f} {q[0]:.9f}\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
# A simulated run's own attitude error and what it follows (issue 24, RESULTS.md "What the sessions'
# periodic attitude error is"): per frame, the world-frame rotation error of the run's poses against the
# simulation's truth (LiDAR frames, as merge_loop_errors.py), its mean removed and detrended with a 21-frame
# moving mean; prints per axis its standard deviation, its correlation with the true body rates, world
# rates, angular and linear accelerations (lags -1..1), and the autocorrelation of its largest axis at
# lags 1..10 (a 5-frame period at 10 Hz is the 2 Hz gait line of the simulated IMU's vibration).
#   scripts/attitude_error_periodicity.py SIM_DIR RUN_TUM
#   e.g. scripts/attitude_error_periodicity.py DIR/sim0 DIR/batch/sim0/odometry_tum.txt
import math, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from merge_loop_errors import session_truth  # noqa: E402
from merge_place_errors import mean_rotation, rotation_vector_deg, tum_rows  # noqa: E402


def detrend(x, w=10):
    out = []
    for i in range(len(x)):
        a, b = max(0, i - w), min(len(x), i + w + 1)
        out.append(x[i] - sum(x[a:b]) / (b - a))
    return out


def corr(a, b):
    ma, mb = sum(a) / len(a), sum(b) / len(b)
    sa = math.sqrt(sum((x - ma) ** 2 for x in a))
    sb = math.sqrt(sum((y - mb) ** 2 for y in b))
    return sum((x - ma) * (y - mb) for x, y in zip(a, b)) / (sa * sb + 1e-30)


def lagged(a, b, lag):  # corr(a[i], b[i - lag])
    return corr(a[lag:], b[:len(b) - lag]) if lag >= 0 else corr(a[:lag], b[-lag:])


def main():
    sim, run = os.path.abspath(sys.argv[1]), sys.argv[2]
    root, name = os.path.dirname(sim), os.path.basename(sim)
    if not name.startswith('sim') or not name[3:].isdigit():
        sys.exit('SIM_DIR must be named sim<k> (merge_loop_errors.session_truth reads ROOT/sim<k>)')
    gt, ext = session_truth(root, int(name[3:]))
    rows = [(t, P * ext[0], gt[t] * ext[1]) for t, P in tum_rows(run) if t in gt]
    n = len(rows)
    D = [P * G.inv() for _, P, G in rows]
    M = mean_rotation(D[::5])
    e = [rotation_vector_deg(M.inv() * d) for d in D]
    err = [detrend([v[i] for v in e]) for i in range(3)]

    def rate(i, world):
        if i == 0:
            return [0.0, 0.0, 0.0]
        a, b = rows[i - 1][2], rows[i][2]
        R = b * a.inv() if world else a.inv() * b
        dt = (rows[i][0] - rows[i - 1][0]) / 1e3
        return [x / dt for x in rotation_vector_deg(R)]

    body = [detrend([rate(i, False)[j] for i in range(n)]) for j in range(3)]
    world = [detrend([rate(i, True)[j] for i in range(n)]) for j in range(3)]
    ang_acc = [[w[i] - w[i - 1] if i else 0.0 for i in range(n)] for w in world]
    lin_acc = [[0.0] * n for _ in range(3)]
    for i in range(1, n - 1):
        dt = (rows[i + 1][0] - rows[i][0]) / 1e3
        for j in range(3):
            lin_acc[j][i] = (rows[i + 1][2].t[j] - 2 * rows[i][2].t[j] + rows[i - 1][2].t[j]) / dt ** 2
    lin_acc = [detrend(a) for a in lin_acc]
    print(f"{n} frames")
    for i in range(3):
        sd = math.sqrt(sum(x * x for x in err[i]) / n)
        print(f"axis {i}: error sd {sd:.4f} deg")
    ax = max(range(3), key=lambda i: sum(x * x for x in err[i]))
    for label, signal in (("body rate", body), ("world rate", world), ("world angular acceleration", ang_acc),
                          ("linear acceleration", lin_acc)):
        for lag in (-1, 0, 1):
            print(f"corr(error axis {ax}, {label} x/y/z) lag {lag:+d}:",
                  " ".join(f"{lagged(err[ax], signal[j], lag):+.2f}" for j in range(3)))
    print(f"autocorrelation of axis {ax} at lags 1..10:",
          " ".join(f"{corr(err[ax][L:], err[ax][:-L]):+.2f}" for L in range(1, 11)))


if __name__ == '__main__':
    main()

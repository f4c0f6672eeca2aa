#!/usr/bin/env python3
"""Accuracy of weightings on degenerate and easy worlds (issue 22), from scripts/degenerate_accuracy_runs.sh.

    scripts/degenerate_accuracy_table.py ROOT [--baseline uniform] [--variants pgff,pgff-deg,...]
                                              [--segment tunnel] [--json]

ROOT holds WORLD-sSEED/sim (manifest.json, gt_scan_end_tum.txt) and WORLD-sSEED/VARIANT/ run folders.
Per run: ATE (RMSE of positions after a 4-DoF yaw + translation least-squares alignment: gravity is
observable, and the degenerate worlds are straight lines on which SE(3) Umeyama is undetermined), the
drift along/across the labelled degenerate segment (aligned at its entry, as segment_axis_drift.py), and
the mean IEKF iterations of the frames that ran an update. Per world and variant: mean ATE, the mean of the
per-seed ratios to the baseline, and the exact two-sided paired Wilcoxon signed-rank p-value of the
variant against the baseline (no scipy on the machine: all 2^n sign patterns are enumerated).
"""
import argparse
import csv
import itertools
import json
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import segment_axis_drift as sad  # noqa: E402  (read_tum, rotation, ...)


def yaw_align(gt_xyz, est_xyz):
    """Least-squares yaw + translation taking est onto gt; returns the aligned est positions."""
    n = len(gt_xyz)
    cg = [sum(p[i] for p in gt_xyz) / n for i in range(3)]
    ce = [sum(p[i] for p in est_xyz) / n for i in range(3)]
    s_cos = s_sin = 0.0
    for g, e in zip(gt_xyz, est_xyz):
        gx, gy, ex, ey = g[0] - cg[0], g[1] - cg[1], e[0] - ce[0], e[1] - ce[1]
        s_cos += ex * gx + ey * gy
        s_sin += ex * gy - ey * gx
    yaw = math.atan2(s_sin, s_cos)
    c, s = math.cos(yaw), math.sin(yaw)
    out = []
    for e in est_xyz:
        x, y, z = e[0] - ce[0], e[1] - ce[1], e[2] - ce[2]
        out.append([c * x - s * y + cg[0], s * x + c * y + cg[1], z + cg[2]])
    return out


def ate_m(gt, est):
    stamps = sorted(set(gt) & set(est))
    gt_xyz = [gt[t][0] for t in stamps]
    aligned = yaw_align(gt_xyz, [est[t][0] for t in stamps])
    se = [sum((a - b) ** 2 for a, b in zip(g, e)) for g, e in zip(gt_xyz, aligned)]
    return math.sqrt(sum(se) / len(se))


def segment_drift(sim, gt, est, label):
    manifest = json.loads((sim / "manifest.json").read_text())
    segs = [s for s in manifest.get("segments", []) if s["label"] == label]
    if not segs:
        return None
    seg = segs[0]
    stamps = sorted(set(gt) & set(est))
    first, last = stamps[seg["first_frame"]], stamps[min(seg["last_frame"], len(stamps) - 1)]
    R_align = sad.mat_mat_t(sad.rotation(gt[first][1]), sad.rotation(est[first][1]))
    d_est = sad.mat_vec(R_align, sad.sub(est[last][0], est[first][0]))
    d_gt = sad.sub(gt[last][0], gt[first][0])
    axis = [d_gt[0], d_gt[1], 0.0]
    norm = math.hypot(axis[0], axis[1])
    axis = [v / norm for v in axis]
    err = sad.sub(d_est, d_gt)
    along = sum(a * b for a, b in zip(err, axis))
    across = math.sqrt(max(0.0, sum(v * v for v in err) - along * along))
    return {"along_m": along, "across_m": across, "length_m": norm}


def mean_iterations(run):
    its = []
    with open(run / "frames.csv") as f:
        for row in csv.DictReader(f):
            if row["iterations"] and int(row["iterations"]) > 0:
                its.append(int(row["iterations"]))
    return sum(its) / len(its) if its else float("nan")


def wilcoxon_exact(x, y):
    """Two-sided exact paired Wilcoxon signed-rank p (zero differences dropped, ties mid-ranked)."""
    d = [a - b for a, b in zip(x, y) if a != b]
    n = len(d)
    if n == 0:
        return 1.0
    order = sorted(range(n), key=lambda i: abs(d[i]))
    ranks = [0.0] * n
    i = 0
    while i < n:
        j = i
        while j + 1 < n and abs(d[order[j + 1]]) == abs(d[order[i]]):
            j += 1
        for k in range(i, j + 1):
            ranks[order[k]] = (i + j) / 2.0 + 1.0
        i = j + 1
    w_plus = sum(r for r, v in zip(ranks, d) if v > 0)
    total = sum(ranks)
    centre = total / 2.0
    observed = abs(w_plus - centre)
    extreme = 0
    for signs in itertools.product((0, 1), repeat=n):
        w = sum(r for r, s in zip(ranks, signs) if s)
        if abs(w - centre) >= observed - 1e-9:
            extreme += 1
    return extreme / 2 ** n


def collect(root, label):
    rows = []
    for seq in sorted(p for p in root.iterdir() if (p / "sim" / "manifest.json").exists()):
        world, seed = seq.name.rsplit("-s", 1)
        gt = sad.read_tum(seq / "sim" / "gt_scan_end_tum.txt")
        for run in sorted(p for p in seq.iterdir() if (p / "odometry_tum.txt").exists()):
            est = sad.read_tum(run / "odometry_tum.txt")
            rows.append({"world": world, "seed": int(seed), "variant": run.name, "ate_m": ate_m(gt, est),
                         "segment": segment_drift(seq / "sim", gt, est, label if world != "field" else "field"),
                         "iterations": mean_iterations(run)})
    return rows


def table(rows, baseline, variants):
    by = {(r["world"], r["seed"], r["variant"]): r for r in rows}
    worlds = sorted({r["world"] for r in rows})
    print("| world | variant | seeds | ATE m: mean (per seed) | ATE / " + baseline + " (mean of ratios) | Wilcoxon p "
          "| |along-axis drift| m (mean) | IEKF iterations (mean) |")
    print("|---|---|---|---|---|---|---|---|")
    for world in worlds:
        # Only the seeds every listed variant and the baseline ran: the rows are paired.
        seeds = sorted(s for (w, s, vv) in by if w == world and vv == baseline and
                       all((world, s, v) in by for v in variants))
        for v in variants:
            if not seeds:
                continue
            x = [by[(world, s, v)]["ate_m"] for s in seeds]
            y = [by[(world, s, baseline)]["ate_m"] for s in seeds]
            ratio = sum(a / b for a, b in zip(x, y)) / len(seeds)
            p = wilcoxon_exact(x, y) if v != baseline else float("nan")
            seg = [by[(world, s, v)]["segment"] for s in seeds]
            along = [abs(g["along_m"]) for g in seg if g]
            along_txt = f"{sum(along) / len(along):.3f}" if along else "-"
            its = sum(by[(world, s, v)]["iterations"] for s in seeds) / len(seeds)
            per_seed = " ".join(f"{a:.3f}" for a in x)
            print(f"| {world} | {v} | {','.join(map(str, seeds))} | {sum(x) / len(x):.4f} ({per_seed}) | {ratio:.3f} "
                  f"| {p:.3f} | {along_txt} | {its:.2f} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("root")
    ap.add_argument("--baseline", default="uniform")
    ap.add_argument("--variants", default="")
    ap.add_argument("--segment", default="tunnel")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    rows = collect(pathlib.Path(a.root), a.segment)
    if a.json:
        print(json.dumps(rows, indent=1))
        return
    variants = a.variants.split(",") if a.variants else sorted({r["variant"] for r in rows})
    table(rows, a.baseline, variants)


if __name__ == "__main__":
    main()

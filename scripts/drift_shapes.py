#!/usr/bin/env python3
"""Issue 20: the ATE / path that pure drift shapes give on a route, to read a measured ATE against the
paper's FAST-LIO2 on VBR (0.05-0.11 % of the path). Each shape is applied to the ground truth and scored
with `pgff eval ate --align se3`: a map scale error s, a heading drift d deg per 100 m of path, a vertical
drift v % of path. Usage: scripts/drift_shapes.py GT_TUM [PGFF_BINARY]
"""
import json
import math
import os
import subprocess
import sys
import tempfile


def main():
    gt_path = sys.argv[1]
    pgff = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..", "build", "pgff")
    rows = [[float(x) for x in l.split()] for l in open(gt_path) if l.strip() and not l.startswith("#")]
    path = [0.0]
    for a, b in zip(rows, rows[1:]):
        path.append(path[-1] + math.dist(a[1:4], b[1:4]))
    x0, y0 = rows[0][1], rows[0][2]

    def yaw(d):
        def f(i, r):
            th = math.radians(d * path[i] / 100.0)
            x, y = r[1] - x0, r[2] - y0
            return x0 + x * math.cos(th) - y * math.sin(th), y0 + x * math.sin(th) + y * math.cos(th), r[3]
        return f

    shapes = [(f"scale error {s:g}", (lambda s: lambda i, r: (r[1] * (1 + s), r[2] * (1 + s), r[3] * (1 + s)))(s))
              for s in (0.001, 0.002, 0.005)]
    shapes += [(f"heading drift {d:g} deg / 100 m", yaw(d)) for d in (0.1, 0.3, 1.0)]
    shapes += [(f"vertical drift {v:g} % of path", (lambda v: lambda i, r: (r[1], r[2], r[3] + v / 100 * path[i]))(v))
               for v in (0.1, 0.3)]
    print(f"route {path[-1]:.0f} m; VBR FAST-LIO2 0.05-0.11 % = {0.0005 * path[-1]:.2f}-{0.0011 * path[-1]:.2f} m")
    print("| shape | ATE m | ATE / path % |\n|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name, f in shapes:
            est = os.path.join(tmp, "est.txt")
            with open(est, "w") as o:
                for i, r in enumerate(rows):
                    x, y, z = f(i, r)
                    o.write(f"{r[0]:.9f} {x:.6f} {y:.6f} {z:.6f} {r[4]} {r[5]} {r[6]} {r[7]}\n")
            out = subprocess.run([pgff, "eval", "ate", gt_path, est, "--format", "tum", "--align", "se3", "--json"],
                                 check=True, capture_output=True, text=True).stdout
            ate = json.loads(out)["rmse"]
            print(f"| {name} | {ate:.3f} | {100 * ate / path[-1]:.4f} |")


if __name__ == "__main__":
    main()

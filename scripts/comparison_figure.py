#!/usr/bin/python3
"""The qualitative comparison figure: one held-out patch as input, every method's output and the ground truth.

    /usr/bin/python3 scripts/comparison_figure.py --work build/evaluate-ablation --scan 000006 --methods a,b,... --out P.png

Reads the whole-scan clouds scripts/evaluate_ablation.sh leaves in --work (low/SCAN.bin: the input, its even
rings; gt/SCAN.bin: the full scan; METHOD/SCAN.bin: each method's 2x output; KITTI float32 x y z intensity).
The patch is fixed by a rule, not chosen by eye: the --points ground-truth points nearest to the ground-truth
point closest to (--x, --y) metres; every cloud is cut to the ball around that point which holds them. Drawn
top-down (x right, y up, colour: height) with gnuplot, one panel per cloud.
"""
import argparse
import os
import subprocess
import tempfile

import numpy as np


def read_bin(path):
    return np.fromfile(path, dtype=np.float32).reshape(-1, 4)[:, :3]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", required=True)
    ap.add_argument("--scan", required=True)
    ap.add_argument("--methods", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--x", type=float, default=10.0)
    ap.add_argument("--y", type=float, default=0.0)
    ap.add_argument("--points", type=int, default=4096)
    args = ap.parse_args()
    gt = read_bin(os.path.join(args.work, "gt", args.scan + ".bin"))
    centre = gt[np.argmin(np.hypot(gt[:, 0] - args.x, gt[:, 1] - args.y))]
    radius = np.sort(np.linalg.norm(gt - centre, axis=1))[min(args.points, len(gt)) - 1]
    panels = [("input (even rings)", os.path.join(args.work, "low", args.scan + ".bin"))]
    panels += [(m, os.path.join(args.work, m, args.scan + ".bin")) for m in args.methods.split(",")]
    panels += [("ground truth", os.path.join(args.work, "gt", args.scan + ".bin"))]
    panels = [(name, path) for name, path in panels if os.path.exists(path)]
    cols = 4
    rows = (len(panels) + cols - 1) // cols
    with tempfile.TemporaryDirectory() as tmp:
        script = [f"set terminal pngcairo size {cols * 420},{rows * 400} font ',10'", f"set output '{args.out}'",
                  f"set multiplot layout {rows},{cols} title 'KITTI {args.scan} (held out), {args.points} ground-truth "
                  f"points around ({centre[0]:.1f}, {centre[1]:.1f}) m, top-down; colour: height (m)'",
                  "set size ratio -1", "unset key", "set palette rgb 33,13,10", "set tics font ',8'",
                  f"set xrange [{centre[0] - radius:.2f}:{centre[0] + radius:.2f}]",
                  f"set yrange [{centre[1] - radius:.2f}:{centre[1] + radius:.2f}]",
                  f"set cbrange [{centre[2] - 1:.2f}:{centre[2] + 1.5:.2f}]", "unset colorbox"]
        for i, (name, path) in enumerate(panels):
            cloud = read_bin(path)
            cut = cloud[np.linalg.norm(cloud - centre, axis=1) <= radius]
            data = os.path.join(tmp, f"{i}.txt")
            np.savetxt(data, cut, fmt="%.3f")
            script += [f"set title '{name} ({len(cut)} points)'", f"plot '{data}' using 1:2:3 with dots lc palette"]
        script.append("unset multiplot")
        subprocess.run(["gnuplot"], input="\n".join(script), text=True, check=True)
    print(f"comparison_figure: wrote {args.out} ({len(panels)} panels)")


if __name__ == "__main__":
    main()

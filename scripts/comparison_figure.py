#!/usr/bin/python3
"""The qualitative comparison figure: one held-out patch as input, every method's output and the ground truth.

    /usr/bin/python3 scripts/comparison_figure.py --work build/evaluate-ablation --scan 000006 --methods a,b,... --out P.png
        [--models results/models --kitti ../shared/data/kitti --pcdist build/cli/pcdist]

Reads the whole-scan clouds scripts/evaluate_ablation.sh leaves in --work (low/SCAN.bin: the input, its even
rings; gt/SCAN.bin: the full scan; METHOD/SCAN.bin: each method's 2x output; KITTI float32 x y z intensity).
With --models and --kitti, the clouds missing from --work are made first for SCAN alone (decimate, `pcdist upsample
baseline` for duplicate and interp, `pcdist upsample run --model MODELS/METHOD.pt`), so that the figure can be
drawn from the committed models without the evaluation. The patch is fixed by a rule, not chosen by eye: the
--points ground-truth points nearest to the ground-truth point closest to (--x, --y) metres; every cloud is cut
to the ball around that point which holds them. Drawn top-down (x right, y up, colour: height z in metres, one
colour scale and colour bar for all panels) with gnuplot, one panel per cloud; a PNG and an SVG beside it.
"""
import argparse
import os
import subprocess
import tempfile

import numpy as np

import gnuplot_figure  # scripts/, beside this file


def read_bin(path):
    return np.fromfile(path, dtype=np.float32).reshape(-1, 4)[:, :3]


def make_missing(args, methods):
    """The clouds of SCAN that --work lacks, from --kitti and the models in --models (inference only)."""
    scan = args.scan + ".bin"
    gt = os.path.join(args.work, "gt", scan)
    low = os.path.join(args.work, "low", scan)
    os.makedirs(os.path.dirname(gt), exist_ok=True)
    if not os.path.exists(gt):
        os.symlink(os.path.realpath(os.path.join(args.kitti, scan)), gt)
    if not os.path.exists(low):
        os.makedirs(os.path.dirname(low), exist_ok=True)
        subprocess.run([args.pcdist, "decimate", gt, low, "--keep", "even"], check=True, capture_output=True)
    for m in methods:
        out = os.path.join(args.work, m, scan)
        if os.path.exists(out):
            continue
        os.makedirs(os.path.dirname(out), exist_ok=True)
        if m in ("duplicate", "interp"):
            cmd = [args.pcdist, "upsample", "baseline", "--method", m, low, out]
        elif os.path.exists(os.path.join(args.models, m + ".pt")):
            cmd = [args.pcdist, "upsample", "run", "--model", os.path.join(args.models, m + ".pt"), low, out]
        else:
            continue
        subprocess.run(cmd, check=True, capture_output=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", required=True)
    ap.add_argument("--scan", required=True)
    ap.add_argument("--methods", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--x", type=float, default=10.0)
    ap.add_argument("--y", type=float, default=0.0)
    ap.add_argument("--points", type=int, default=4096)
    ap.add_argument("--models", help="make the clouds --work lacks with these models (METHOD.pt)")
    ap.add_argument("--kitti", help="the folder of SCAN.bin, with --models")
    ap.add_argument("--pcdist", default="build/cli/pcdist")
    args = ap.parse_args()
    methods = args.methods.split(",")
    if args.models:
        make_missing(args, methods)
    gt = read_bin(os.path.join(args.work, "gt", args.scan + ".bin"))
    centre = gt[np.argmin(np.hypot(gt[:, 0] - args.x, gt[:, 1] - args.y))]
    radius = np.sort(np.linalg.norm(gt - centre, axis=1))[min(args.points, len(gt)) - 1]
    panels = [("input (even rings)", os.path.join(args.work, "low", args.scan + ".bin"))]
    panels += [(m, os.path.join(args.work, m, args.scan + ".bin")) for m in methods]
    panels += [("ground truth", os.path.join(args.work, "gt", args.scan + ".bin"))]
    panels = [(name, path) for name, path in panels if os.path.exists(path)]
    cols = 4
    rows = (len(panels) + cols - 1) // cols
    width, height = cols * 420 + 140, rows * 400 + 40
    viridis = ("0 '#440154', 1 '#482878', 2 '#3E4A89', 3 '#31688E', 4 '#26828E', 5 '#1F9E89', 6 '#35B779', "
               "7 '#6DCD59', 8 '#B4DE2C', 9 '#FDE725'")
    with tempfile.TemporaryDirectory() as tmp:
        body = [f"set multiplot layout {rows},{cols} margins 0.04, {1 - 140 / width:.3f}, 0.06, {1 - 70 / height:.3f} "
                f"spacing 0.04, 0.08 title 'KITTI {args.scan} (held out), {args.points} ground-truth "
                f"points around ({centre[0]:.1f}, {centre[1]:.1f}) m, top-down (x forward to the right, y left upwards)'",
                "set size ratio -1", "unset key", f"set palette defined ({viridis})", "set tics font ',8'",
                f"set xrange [{centre[0] - radius:.2f}:{centre[0] + radius:.2f}]",
                f"set yrange [{centre[1] - radius:.2f}:{centre[1] + radius:.2f}]",
                f"set cbrange [{centre[2] - 1:.2f}:{centre[2] + 1.5:.2f}]", "unset colorbox",
                "set xlabel 'x [m]' offset 0,0.8 font ',9'", "set ylabel 'y [m]' offset 1.5,0 font ',9'"]
        for i, (name, path) in enumerate(panels):
            cloud = read_bin(path)
            cut = cloud[np.linalg.norm(cloud - centre, axis=1) <= radius]
            data = os.path.join(tmp, f"{i}.txt")
            np.savetxt(data, cut, fmt="%.3f")
            if i == len(panels) - 1:  # one colour bar, right of the grid, for every panel
                body += [f"set colorbox vertical user origin screen {1 - 110 / width:.3f}, screen 0.15 "
                         "size screen 0.012, screen 0.7", "set cblabel 'height z [m]' font ',10'"]
            body += [f"set title '{name} ({len(cut)} points)'", f"plot '{data}' using 1:2:3 with points pt 7 ps 0.22 lc palette"]
        body.append("unset multiplot")
        gnuplot_figure.write_png_and_svg(args.out, width, height, body)
    print(f"comparison_figure: wrote {args.out} and its .svg ({len(panels)} panels)")


if __name__ == "__main__":
    main()

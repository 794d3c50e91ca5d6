#!/usr/bin/python3
"""plots/learning_curves.png from the ablation's training logs.

    /usr/bin/python3 scripts/learning_curves.py LOGS_DIR [--out plots/learning_curves.png] [--csv DIR]

Reads LOGS_DIR/<loss>-s<seed>.pt.jsonl for the ablation's losses (cd, emd, swd), writes one CSV per run (epoch,
train loss, held-out loss, held-out dropped-ring recall@0.1 on the validation patches) under --csv, and draws
with gnuplot (a PNG and an SVG beside it):
one panel per loss with the training loss (solid) and the held-out loss (dashed) per epoch, one line per seed,
and a panel of the held-out dropped-ring recall@0.1 of every run (epoch 0: the untrained network, i.e. interp).
"""
import argparse
import glob
import json
import os
import re
import sys

import gnuplot_figure  # scripts/, beside this file

LOSSES = ("cd", "emd", "swd")


def read_log(path):
    rows = []
    with open(path) as f:
        for line in f:
            j = json.loads(line)
            if "epoch" not in j:
                continue
            val = j.get("val", {})
            rows.append((j["epoch"], j.get("loss"), val.get("loss", j.get("val_loss")),
                         val.get("dropped_recall_0.1", j.get("val_within_0.1"))))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs")
    ap.add_argument("--out", default="plots/learning_curves.png")
    ap.add_argument("--csv", default="results/ablation_reference/curves")
    args = ap.parse_args()
    os.makedirs(args.csv, exist_ok=True)
    runs = {}
    for path in sorted(glob.glob(os.path.join(args.logs, "*.pt.jsonl"))):
        name = os.path.basename(path)[: -len(".pt.jsonl")]
        m = re.match(r"^(cd|emd|swd)-s(\d+)$", name)
        if not m:
            continue
        csv = os.path.join(args.csv, name + ".csv")
        with open(csv, "w") as f:
            f.write("epoch,train_loss,heldout_loss,heldout_recall\n")
            for r in read_log(path):
                f.write(",".join("" if v is None else repr(v) for v in r) + "\n")
        runs.setdefault(m[1], []).append((int(m[2]), csv))
    if not any(l in runs for l in LOSSES):
        sys.exit(f"learning_curves: no <loss>-s<seed>.pt.jsonl logs in {args.logs}")
    seed_marker = {0: 5, 1: 7, 2: 9, 3: 11}  # one marker per seed; one colour per loss (plots/palette.gp)
    # epochs are a continuous training axis: each run's points are joined
    last = max(int(open(csv).read().strip().splitlines()[-1].split(",")[0]) for rs in runs.values() for _, csv in rs)
    gp = ["load 'plots/palette.gp'", "set datafile separator ','", "set key below horizontal maxcols 3 box",
          "set xlabel 'epoch' offset 0,0.6", "set grid", f"set xrange [-0.5:{last + 0.5}]", "set autoscale yfix",
          "set offsets 0, 0, graph 0.06, graph 0.06",
          "set multiplot layout 1,4 title 'Learning curves of the loss ablation (" + args.logs + ")'"]
    for loss in LOSSES:
        gp += [f"set title '{loss}-trained: training (solid) and held-out (dashed) loss'",
               "set format y '%.3g'", f"set ylabel '{loss} loss (normalised patch units)'"]
        plots = []
        for seed, csv in sorted(runs.get(loss, [])):
            style = f"lw 2 lc rgb colour('{loss}') pt {seed_marker.get(seed, 6)} ps 0.8"
            plots.append(f"'{csv}' every ::2 using 1:2 with linespoints {style} dt 1 title 'seed {seed} train'")
            plots.append(f"'{csv}' every ::1 using 1:3 with linespoints {style} dt 2 title 'seed {seed} held-out'")
        gp.append("plot " + ", ".join(plots) if plots else "plot 0 notitle")
    gp += ["set title 'held-out dropped-ring recall@0.1 m (validation patches)'",
           "set ylabel 'recall (fraction of dropped-ring points within 0.1 m)'", "set format y '%.2f'"]
    plots = []
    for loss in LOSSES:
        for seed, csv in sorted(runs.get(loss, [])):
            plots.append(f"'{csv}' every ::1 using 1:4 with linespoints lw 1.5 pt {seed_marker.get(seed, 6)} ps 0.8 "
                         f"lc rgb colour('{loss}') title '{loss} seed {seed}'")
    gp.append("plot " + ", ".join(plots))
    gp.append("unset multiplot")
    gnuplot_figure.write_png_and_svg(args.out, 1900, 640, gp)
    print(f"wrote {args.out} and {args.csv}/*.csv")


if __name__ == "__main__":
    main()

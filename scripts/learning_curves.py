#!/usr/bin/python3
"""plots/learning_curves.png from the ablation's training logs (issue 11).

    /usr/bin/python3 scripts/learning_curves.py LOGS_DIR [--out plots/learning_curves.png] [--csv DIR]

Reads LOGS_DIR/<loss>-s<seed>.pt.jsonl for the ablation's losses (cd, emd, swd), writes one CSV per run (epoch,
train loss, held-out loss, held-out dropped-ring recall@0.1 on the validation patches) under --csv, and draws
with gnuplot:
one panel per loss with the training loss (solid) and the held-out loss (dashed) per epoch, one line per seed,
and a panel of the held-out dropped-ring recall@0.1 of every run (epoch 0: the untrained network, i.e. interp).
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys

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
    colours = ["#1f4e9c", "#b03a2e", "#2e7d32", "#7b1fa2"]
    gp = ["set terminal pngcairo size 1800,480 font ',10'", f"set output '{args.out}'", "set datafile separator ','",
          "set key top right", "set xlabel 'epoch'", "set grid",
          "set multiplot layout 1,4 title 'Learning curves of the loss ablation (" + args.logs + ")'"]
    for loss in LOSSES:
        gp += [f"set title '{loss}-trained: training (solid) and held-out (dashed) loss' noenhanced",
               "set logscale y", "set ylabel 'loss (normalised patch units)'"]
        plots = []
        for i, (seed, csv) in enumerate(sorted(runs.get(loss, []))):
            c = colours[i % len(colours)]
            plots.append(f"'{csv}' every ::2 using 1:2 with lines lw 2 lc rgb '{c}' title 'seed {seed} train'")
            plots.append(f"'{csv}' every ::1 using 1:3 with lines lw 2 dt 2 lc rgb '{c}' title 'seed {seed} held-out'")
        gp.append("plot " + ", ".join(plots) if plots else "plot 0 notitle")
        gp.append("unset logscale y")
    gp += ["set title 'held-out dropped-ring recall@0.1 m (validation patches)' noenhanced",
           "set ylabel 'recall'", "set key bottom right"]
    plots = []
    for j, loss in enumerate(LOSSES):
        for seed, csv in sorted(runs.get(loss, [])):
            plots.append(f"'{csv}' every ::1 using 1:4 with linespoints pt 7 ps 0.5 lc rgb '{colours[j]}' "
                         f"title '{loss} s{seed}'")
    gp.append("plot " + ", ".join(plots))
    gp.append("unset multiplot")
    subprocess.run(["gnuplot"], input="\n".join(gp) + "\n", text=True, check=True)
    print(f"wrote {args.out} and {args.csv}/*.csv")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""plots/which_loss_curves*.png: the learning curves of the loss ablation, one learner per figure.

    /usr/bin/python3 scripts/which_loss_curves.py [LOGS_DIR] [--learner ring|paper|reference] [--out PNG]

Reads LOGS_DIR/<loss>-s<seed>.pt.jsonl (the ring refiner) or LOGS_DIR/<learner>-<loss>-s<seed>.pt.jsonl (a patch
network of the loss study; default LOGS_DIR results/which_loss/logs, written by scripts/which_loss.sh) and draws
the validation F@0.1 of the new points per epoch (epoch 0: the initialisation; the ring refiner's is interp), one
colour per loss (plots/palette.gp; SWD p = 2 dashed, Huber brown), one marker per seed. The ring refiner saves its
best epoch, a patch network its last. One CSV per run beside the logs (LOGS_DIR/<run>.csv: epoch, training loss,
validation F@0.1). Default --out: plots/which_loss_curves.png (ring), plots/which_loss_curves_<learner>.png.
"""
import argparse
import glob
import json
import os
import re
import sys

import gnuplot_figure  # scripts/, beside this file

RUN = re.compile(r"^(?:(?P<learner>paper|reference)-)?(?P<loss>.+)-s(?P<seed>\d+)$")
TITLE = {"ring": "The ring refiner trained with each loss: validation F@0.1 per epoch (epoch 0 = interp)",
         "paper": "The paper's network (base duplicate, xyz) trained with each loss: validation F@0.1 per epoch",
         "reference": "The reference network (base interp, sensor features) trained with each loss: validation F@0.1 per epoch"}
STYLE = {"huber": "lc rgb '#8C564B' dt 1", "cd": "lc rgb colour('cd') dt 1", "emd": "lc rgb colour('emd') dt 1",
         "swd-p1": "lc rgb colour('swd') dt 1", "swd": "lc rgb colour('swd') dt 1", "swd-p2": "lc rgb colour('swd') dt 2",
         "sinkhorn": "lc rgb colour('sinkhorn') dt 1", "hd": "lc rgb colour('hd') dt 1"}
MARKER = {0: 5, 1: 7, 2: 9, 3: 11}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("logs", nargs="?", default="results/which_loss/logs")
    ap.add_argument("--learner", choices=list(TITLE), default="ring")
    ap.add_argument("--out")
    a = ap.parse_args()
    out = a.out or ("plots/which_loss_curves.png" if a.learner == "ring" else f"plots/which_loss_curves_{a.learner}.png")
    runs = []
    interp = None
    for path in sorted(glob.glob(os.path.join(a.logs, "*.pt.jsonl"))):
        name = os.path.basename(path)[: -len(".pt.jsonl")]
        m = RUN.match(name)
        if not m or (m["learner"] or "ring") != a.learner:
            continue
        with open(path) as f:
            rows = [json.loads(line) for line in f if line.strip()]
        # the ring refiner logs val_f, a patch network val["f_0.1"]
        curve = [dict(r, val_f=r["val_f"] if "val_f" in r else r["val"]["f_0.1"]) for r in rows
                 if "epoch" in r and "event" not in r and ("val_f" in r or "f_0.1" in r.get("val", {}))]
        csv = os.path.join(a.logs, name + ".csv")
        with open(csv, "w") as f:
            f.write("epoch,train_loss,val_f\n")
            for r in curve:
                f.write(f"{r['epoch']},{'' if r.get('loss') is None else repr(r['loss'])},{r['val_f']!r}\n")
        if a.learner == "ring":
            interp = curve[0]["val_f"] if curve else interp
        runs.append((m["loss"], int(m["seed"]), csv))
    if not runs:
        sys.exit(f"which_loss_curves: no {a.learner} runs ({'' if a.learner == 'ring' else a.learner + '-'}<loss>-s<seed>.pt.jsonl) in {a.logs}")
    order = list(STYLE)
    runs.sort(key=lambda r: (order.index(r[0]) if r[0] in order else len(order), r[0], r[1]))
    gp = ["load 'plots/palette.gp'", "set datafile separator ','", "set key outside right top box",
          "set xlabel 'epoch'", "set ylabel 'validation F@0.1 of the new points'", "set grid", "set format y '%.3f'",
          f"set title \"{TITLE[a.learner]}\""]
    plots = [f"{interp!r} with lines lw 1 lc rgb colour('interp') dt 3 title 'interp'"] if interp is not None else []
    for loss, seed, csv in runs:
        style = STYLE.get(loss, "lc rgb '#999999' dt 1")
        plots.append(f"'{csv}' every ::{1 if a.learner == 'ring' else 0} using 1:3 with linespoints lw 1.5 {style} pt {MARKER.get(seed, 6)} ps 0.7 "
                     f"title '{loss} seed {seed}'")
    gp.append("plot " + ", ".join(plots))
    gnuplot_figure.write_png_and_svg(out, 1400, 700, gp)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()

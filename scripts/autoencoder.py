#!/usr/bin/python3
"""The PointNet autoencoder experiment: PointNetFCAE trained with CD, EMD and SWD, scored on held-out KITTI.

    /usr/bin/python3 scripts/autoencoder.py --pcdist BIN --kitti DIR --models DIR --out results/autoencoder.md \
        --figure plots/autoencoder.png [--figure-only]

--models holds fcae-cd.pt, fcae-emd.pt, fcae-swd.pt, or every seed's fcae-<loss>-s<seed>.pt (each with its training log
.pt.jsonl, which the table's protocol sentence is read from), trained by scripts/train_comparison.sh
(`pcdist upsample train --model fcae --loss L --config reference`: 2048-point patches in, 2048 points out). Each is
scored by `pcdist upsample eval --data kitti:DIR --val-split test --split val --patches 16` on the test split of
data/splits.json, KITTI 000006 and 000007 (32 patches, the same for every model): CD, EMD, SWD (normalised patch units), F-score and the recall of the
kept- and dropped-ring points at 0.1 m, scan-line fidelity, coverage, and PU-GAN's uniform term (the target's
own value beside it). Intervals: 95 % percentile bootstrap over the scans, a scan's patches together, and over the
seeds when there are several (scripts/scene_intervals.py); paired differences between losses on the same patches
(and seed number), then resampled alike. The figure shows one held-out patch (eval's patch 0) and the
three reconstructions, top-down (a PNG and an SVG beside it). --figure-only draws the figure alone: the same
evaluations (a few seconds per model), no table written.
"""
import argparse
import json
import os
import subprocess
import tempfile

import numpy as np

from scene_intervals import interval as scene_interval, per_scan_rows
from table_support import provenance, revision
import table_support
import gnuplot_figure  # scripts/, beside this file

LOSSES = ("cd", "emd", "swd")
COLUMNS = [  # per-patch key, label, format, higher is better
    ("cd", "CD", "{:.5f}", False), ("emd", "EMD", "{:.4f}", False), ("swd", "SWD", "{:.4f}", False),
    ("f_0.1", "F@0.1 m", "{:.3f}", True), ("kept_recall_0.1", "kept R@0.1", "{:.3f}", True),
    ("dropped_recall_0.1", "dropped R@0.1", "{:.3f}", True), ("fidelity", "fidelity (beam spacings)", "{:.3f}", False),
    ("coverage", "coverage", "{:.3f}", True), ("uniform", "uniform term", "{:.4f}", False),
]


def by_scan(per_patch, key):
    """(scan names, 1 x scans x patches array) of one per-patch value (NaN-padded): a scan's patches in its row."""
    groups = {}
    for p in per_patch:
        groups.setdefault(p["scan"], []).append(p[key])
    width = max(len(v) for v in groups.values())
    return list(groups), np.array([[v + [np.nan] * (width - len(v)) for v in groups.values()]], dtype=float)


def interval(values):
    """(mean, [low, high]): the mean over scans and its 95 % scene bootstrap interval."""
    c = scene_interval(values)
    return c["mean"], c["ci95"]


def cell(mean_ci, fmt, signed=False):
    f = ("{:+" + fmt[2:]) if signed else fmt
    m, (lo, hi) = mean_ci
    return f"{f.format(m)} [{f.format(lo)}, {f.format(hi)}]"


def model_files(models, loss):
    """[(seed, path)] of the models trained with `loss`: fcae-<loss>.pt (one model, seed 0) or every fcae-<loss>-s<seed>.pt
    whose training has finished (table_support.finished)."""
    one = os.path.join(models, f"fcae-{loss}.pt")
    if os.path.exists(one):
        return [(0, one)]
    seeds = sorted((int(f[len(f"fcae-{loss}-s"):-3]), os.path.join(models, f)) for f in os.listdir(models)
                   if f.startswith(f"fcae-{loss}-s") and f.endswith(".pt") and f[len(f"fcae-{loss}-s"):-3].isdigit()
                   and table_support.finished(os.path.join(models, f + ".jsonl")))
    if not seeds:
        raise SystemExit(f"autoencoder: no fcae-{loss}.pt or fcae-{loss}-s<seed>.pt in {models} (train it: bash scripts/train_comparison.sh)")
    return seeds


def training_of(model):
    """What the protocol sentence says about a model's training, from its log: steps, data, the train split."""
    with open(model + ".jsonl") as f:
        lines = [json.loads(line) for line in f if line.strip()]
    start = next(line for line in lines if line.get("event") == "start")
    steps = max((line.get("step", 0) for line in lines), default=0)
    split = start.get("splits", {}).get("train")
    return {"steps": steps, "batch": start["config"]["batch"], "config": start["config"]["name"],
            "data": start["data"] + (f", the {split} split of data/splits.json" if split else "")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ("--pcdist", "--kitti", "--models", "--figure"):
        ap.add_argument(name, required=True)
    ap.add_argument("--out", help="the table (markdown; its JSON beside it); required unless --figure-only")
    ap.add_argument("--figure-only", action="store_true", help="draw the figure, write no table")
    args = ap.parse_args()
    if not args.out and not args.figure_only:
        ap.error("--out is required unless --figure-only")
    files = {loss: model_files(args.models, loss) for loss in LOSSES}
    if len({tuple(seed for seed, _ in f) for f in files.values()}) > 1:  # differences pair seed s with seed s
        raise SystemExit("autoencoder: the losses have different seeds finished (" +
                         "; ".join(f"{loss} {[seed for seed, _ in f]}" for loss, f in files.items()) + "): score them when all have")
    evals, dumps = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for loss in LOSSES:
            evals[loss] = []
            for seed, model in files[loss] if not args.figure_only else files[loss][:1]:
                dump = os.path.join(tmp, f"{loss}-s{seed}")
                out = subprocess.run([args.pcdist, "upsample", "eval", "--model", model, "--data",
                                      f"kitti:{args.kitti}", "--val-split", "test", "--split", "val", "--patches", "16", "--format", "json",
                                      "--dump", dump, "--dump-patch", "0", "--threads", "2"],
                                     capture_output=True, text=True, check=True)
                evals[loss].append(json.loads(out.stdout))
                if loss not in dumps:  # the figure: the first seed's reconstructions
                    dumps[loss] = {k: np.loadtxt(os.path.join(dump, k + ".xyz"), ndmin=2)[:, :3] for k in ("output", "target")}
        draw(dumps, args.figure)
    if args.figure_only:
        print(f"autoencoder: wrote {args.figure} and its .svg")
        return
    scans = by_scan(evals["cd"][0]["per_patch"], "cd")[0]
    per = {loss: {k: np.concatenate([by_scan(e["per_patch"], k)[1] for e in evals[loss]])
                  for k, *_ in COLUMNS + [("uniform_target",)]} for loss in LOSSES}
    n = len(evals["cd"][0]["per_patch"])
    seeds = {loss: [seed for seed, _ in files[loss]] for loss in LOSSES}
    trained = {loss: [training_of(model) for _, model in files[loss]] for loss in LOSSES}
    steps = sorted({t["steps"] for ts in trained.values() for t in ts})
    first = trained["cd"][0]
    seed_text = (f"seed {seeds['cd'][0]}" if all(len(v) == 1 for v in seeds.values())
                 else "seeds " + "; ".join(f"{loss} {','.join(map(str, seeds[loss]))}" for loss in LOSSES))
    summary = {loss: {k: interval(per[loss][k]) for k, *_ in COLUMNS} for loss in LOSSES}
    per_scan = {loss: {k: per_scan_rows(per[loss][k], scans) for k, *_ in COLUMNS} for loss in LOSSES}
    target_uniform = interval(per["cd"]["uniform_target"])
    diffs = {f"{a} - cd": {k: interval(per[a][k] - per["cd"][k]) for k, *_ in COLUMNS} for a in ("emd", "swd")}
    diffs["swd - emd"] = {k: interval(per["swd"][k] - per["emd"][k]) for k, *_ in COLUMNS}
    rev = revision()
    size = evals["cd"][0]["points_out"]
    lines = ["# PointNetFCAE: what CD, EMD and SWD make an autoencoder reconstruct", "",
             f"Made by `/usr/bin/python3 scripts/autoencoder.py --pcdist {args.pcdist} --kitti {args.kitti} --models "
             f"{args.models} --out {args.out} --figure {args.figure}` at revision `{rev}`.", "",
             f"PointNetFCAE (fcae.hpp: PointNet encoder to a 128-d code, fully connected decoder to {size} points) trained "
             f"with each loss by the same protocol (config `{first['config']}`: {'-'.join(map(str, steps))} steps of "
             f"{first['batch']} patches, {first['data']}, {seed_text}), scored on {n} held-out patches of KITTI {' and '.join(s.removesuffix('.bin') for s in scans)} ({size} points "
             f"each: the kept rings are rows 0-{size // 2 - 1} of the target, the dropped rings {size // 2}-{size - 1}; CD, EMD, SWD in "
             "normalised patch units, recalls in metres). Mean over seeds and scans [95 % bootstrap interval over scans "
             "and seeds, a scan's patches resampled together]. Higher is "
             f"better for F, recalls, coverage; lower for the rest. The ground truth's own uniform term: "
             f"{cell(target_uniform, '{:.4f}')}.", "",
             "| loss | " + " | ".join(c[1] for c in COLUMNS) + " |", "|---|" + "---|" * len(COLUMNS)]
    for loss in LOSSES:
        lines.append(f"| {loss} | " + " | ".join(cell(summary[loss][k], f) for k, _, f, _ in COLUMNS) + " |")
    lines += ["", "Paired differences (same patches):", "", "| difference | " + " | ".join(c[1] for c in COLUMNS) + " |",
              "|---|" + "---|" * len(COLUMNS)]
    for name, d in diffs.items():
        lines.append(f"| {name} | " + " | ".join(cell(d[k], f, True) for k, _, f, _ in COLUMNS) + " |")
    lines += ["", f"The reconstructions of one held-out patch: `{args.figure}`.", ""]
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.splitext(args.out)[0] + ".json", "w") as f:
        json.dump({"revision": rev, "provenance": provenance(seed=0), "patches": n, "seeds": seeds, "training": trained,
                   "summary": summary, "paired": diffs,
                   "per_scan": per_scan, "uniform_target": target_uniform}, f, indent=1)
    print(f"autoencoder: wrote {args.out} and {args.figure}")


def draw(dumps, out):
    """Top-down panels of the target and each reconstruction (x right, y up, metres; colour: height z in metres,
    one scale and one colour bar for all), as out (PNG) and an SVG beside it."""
    target = dumps["cd"]["target"]
    centre, radius = target.mean(axis=0), np.max(np.linalg.norm(target[:, :2] - target[:, :2].mean(axis=0), axis=1))
    z_lo, z_hi = np.percentile(target[:, 2], [2, 98])
    panels = [("ground truth (the input)", target)] + [(f"{loss}-trained reconstruction", dumps[loss]["output"]) for loss in LOSSES]
    viridis = ("0 '#440154', 1 '#482878', 2 '#3E4A89', 3 '#31688E', 4 '#26828E', 5 '#1F9E89', 6 '#35B779', "
               "7 '#6DCD59', 8 '#B4DE2C', 9 '#FDE725'")
    width, height = 1800, 480
    with tempfile.TemporaryDirectory() as tmp:
        body = [f"set multiplot layout 1,4 margins 0.04, {1 - 120 / width:.3f}, 0.12, 0.86 spacing 0.03 "
                f"title 'PointNetFCAE on a held-out KITTI patch ({len(target)} points), top-down (x forward to the right, y left upwards)'",
                "set size ratio -1", "unset key", "set tics font ',8'", f"set palette defined ({viridis})",
                f"set xrange [{centre[0] - radius:.2f}:{centre[0] + radius:.2f}]",
                f"set yrange [{centre[1] - radius:.2f}:{centre[1] + radius:.2f}]",
                f"set cbrange [{z_lo:.2f}:{z_hi:.2f}]", "unset colorbox",
                "set xlabel 'x [m]' offset 0,0.8 font ',9'", "set ylabel 'y [m]' offset 1.5,0 font ',9'"]
        for i, (name, cloud) in enumerate(panels):
            data = os.path.join(tmp, f"{i}.txt")
            np.savetxt(data, cloud, fmt="%.3f")
            if i == len(panels) - 1:
                body += [f"set colorbox vertical user origin screen {1 - 95 / width:.3f}, screen 0.15 "
                         "size screen 0.01, screen 0.7", "set cblabel 'height z [m]' font ',10'"]
            body += [f"set title '{name}'", f"plot '{data}' using 1:2:3 with points pt 7 ps 0.3 lc palette"]
        body.append("unset multiplot")
        gnuplot_figure.write_png_and_svg(out, width, height, body)


if __name__ == "__main__":
    main()

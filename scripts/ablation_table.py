#!/usr/bin/python3
"""The loss-ablation tables from `pcdist evaluate` outputs and the training logs.

    /usr/bin/python3 scripts/ablation_table.py --evals DIR --logs DIR --command C --out results/X.md --json results/X.json

--evals holds <method>.json (whole scans) and <method>_patches.json (patch protocol) per method, as written by
scripts/evaluate_ablation.sh: baselines (`duplicate`, `interp`) and trained runs named `<setting>-s<seed>`
(`cd-s0`, `swd-L1000-s0`, `paper-emd-s0`, ...). --logs holds each run's training log `<run>.pt.jsonl`.

Statistics (scripts/scene_intervals.py: every interval 95 %, percentile bootstrap over scenes, 10000
resamples, seed 0):
  - a setting's value = mean over its seeds and the held-out scans of each scan's mean over its units (the
    whole scan, or its patches);
  - its interval: a two-way bootstrap, seeds and scans resampled independently, a scan's patches together
    (a baseline has one "seed");
  - "vs interp": the paired difference setting - interp on the same unit, averaged the same way, with the
    same bootstrap. Pairing removes the between-scan spread that dominates the unpaired intervals.
  - loss vs loss: the paired difference on the same unit and seed number.
  - the JSON keeps each cell's per-scan rows ("per_scan").
The tables name the revision of the working tree they were made from.
"""
import argparse
import glob
import json
import os
import re

import numpy as np

from scene_intervals import interval, paired_interval, per_scan_rows
import table_support
from table_support import get, provenance, revision

METRICS = [  # key, label, path in a scan's (or patch's) evaluation, format, higher is better
    ("f", "F@0.1", ("fscore", "0.1", "f"), "{:.3f}", True),
    ("dropped", "dropped R@0.1", ("dropped_rings", "recall", "0.1"), "{:.3f}", True),
    ("kept", "kept R@0.1", ("kept_rings", "recall", "0.1"), "{:.3f}", True),
    ("cd", "CD (m²)", ("cd",), "{:.4f}", False),
    ("hd", "HD (m)", ("hd",), "{:.2f}", False),
    ("emd", "EMD (m)", ("emd",), "{:.3f}", False),
    ("swd", "SWD (m)", ("swd",), "{:.3f}", False),
    ("range_mae", "range MAE (m)", ("range_mae",), "{:.3f}", False),
]
RUN_NAME = re.compile(r"^(?P<setting>.+)-s(?P<seed>\d+)$")
BASELINES = ("duplicate", "interp", "midpoint")
RUN_FILES = {}  # (setting, seed) -> the file stem it was read from (its log: <stem>.pt.jsonl)


def units(evaluation, patches):
    """Per held-out unit (scan, or (scan, patch)), its metric values: {unit name: {key: value}}."""
    out = {}
    for scan in evaluation["scans"]:
        items = [(scan["name"], scan)] if not patches else [(f"{scan['name']}#{i}", p) for i, p in enumerate(scan["patches"])]
        for name, item in items:
            out[name] = {k: get(item, path) for k, _, path, _, _ in METRICS}
    return out


def whole_emd_scope(evals):
    """How the whole-scan evaluations in `evals` scored EMD (table_support.emd_scope_of of interp's)."""
    with open(os.path.join(evals, "interp.json")) as f:
        return table_support.emd_scope_of(json.load(f))


def load(evals, patches):
    """{setting: {seed: {unit: {key: value}}}} for every method in evals (baselines get seed -1)."""
    suffix = "_patches.json" if patches else ".json"
    settings = {}
    for path in sorted(glob.glob(os.path.join(evals, "*" + suffix))):
        name = os.path.basename(path)[: -len(suffix)]
        if not patches and name.endswith("_patches"):
            continue
        with open(path) as f:
            evaluation = json.load(f)
        m = RUN_NAME.match(name)
        if m:
            setting, seed = m["setting"], int(m["seed"])
        else:  # a baseline, or a committed model named after its setting alone (results/models/cd.pt: seed 0)
            setting, seed = name, (-1 if name in BASELINES else 0)
        settings.setdefault(setting, {})[seed] = units(evaluation, patches)
        RUN_FILES[(setting, seed)] = name
    return settings


def scan_groups(unit_names):
    """The units grouped by scan, in order of appearance: [(scan, [unit names])] (a patch "scan#i" in its scan)."""
    groups = {}
    for u in unit_names:
        scan, hash_, index = u.rpartition("#")
        groups.setdefault(scan if hash_ and index.isdigit() else u, []).append(u)
    return list(groups.items())


def matrix(runs, key, unit_names):
    """seeds x scans x units-per-scan array of one metric (NaN where missing): a scan's patches share its row."""
    groups = scan_groups(unit_names)
    out = np.full((len(runs), len(groups), max(len(us) for _, us in groups)), np.nan)
    for i, seed in enumerate(sorted(runs)):
        for j, (_, us) in enumerate(groups):
            for k, u in enumerate(us):
                value = runs[seed].get(u, {}).get(key)
                if value is not None:
                    out[i, j, k] = value
    return out


def summarise(settings, reference="interp"):
    """Per setting: seeds, and per metric its mean, interval, per-scan rows and paired difference to the reference."""
    ref = settings.get(reference)
    unit_names = sorted(next(iter(ref.values())).keys()) if ref else None
    out = {}
    for setting, runs in settings.items():
        names = unit_names or sorted(next(iter(runs.values())).keys())
        scans = [scan for scan, _ in scan_groups(names)]
        row = {"seeds": sorted(s for s in runs if s >= 0), "units": len(names), "scans": len(scans), "metrics": {}}
        for key, *_ in METRICS:
            values = matrix(runs, key, names)
            if np.all(np.isnan(values)):
                continue
            c = interval(values)
            cell = {"mean": c["mean"], "ci95": c["ci95"], "per_scan": per_scan_rows(values, scans)}
            if ref and setting != reference:
                ref_values = matrix(ref, key, names)  # one row: broadcast over the setting's seeds
                d = paired_interval(values, ref_values)
                cell["vs_" + reference] = {"mean": d["mean"], "ci95": d["ci95"],
                                           "per_scan": per_scan_rows(values - ref_values, scans)}
            row["metrics"][key] = cell
        out[setting] = row
    return out


def paired(settings, a, b, key):
    """a - b on the same units and seed numbers (seeds both have): mean, two-way scene interval, per-scan rows."""
    seeds = sorted(set(settings[a]) & set(settings[b]))
    names = sorted(next(iter(settings[a].values())).keys())
    va = matrix({s: settings[a][s] for s in seeds}, key, names)
    vb = matrix({s: settings[b][s] for s in seeds}, key, names)
    d = paired_interval(va, vb)
    return {"mean": d["mean"], "ci95": d["ci95"], "seeds": seeds,
            "per_scan": per_scan_rows(va - vb, [scan for scan, _ in scan_groups(names)])}


def training_stats(logs, run):
    """From <run>.pt.jsonl: epochs, steps, median steps/s, last train loss, training seconds, and from the start
    line the revision, loss options, data and splits ({"file_hash", "train", "validation"}; None in logs from
    before named splits)."""
    path = os.path.join(logs, run + ".pt.jsonl")
    if not os.path.exists(path):
        return None
    epochs, start = [], None
    with open(path) as f:
        for line in f:
            j = json.loads(line)
            if j.get("event") in ("start", "resume"):
                start = start or j
            elif j.get("epoch", 0) >= 1:
                epochs.append(j)
    if not epochs:
        return None
    return {"epochs": epochs[-1]["epoch"], "steps": epochs[-1]["step"],
            "steps_per_second": float(np.median([e["steps_per_second"] for e in epochs])),
            "last_train_loss": epochs[-1]["loss"], "seconds": epochs[-1]["seconds"],  # cumulative in the logs
            "revision": start.get("revision") if start else None,
            "loss_options": start.get("loss_options") if start else None,
            "data": start.get("data") if start else None, "splits": start.get("splits") if start else None}


def fmt_interval(cell, fmt, signed=False):
    f = ("{:+" + fmt[2:]) if signed else fmt
    return f.format(cell["mean"]) + " [" + f.format(cell["ci95"][0]) + ", " + f.format(cell["ci95"][1]) + "]"


def order(settings):
    baselines = [s for s in ("duplicate", "interp") if s in settings]
    main = [s for s in ("cd", "emd", "swd", "sinkhorn") if s in settings]
    return baselines + main + sorted(s for s in settings if s not in baselines + main)


def table(summary, names, keys, with_diff):
    cols = [m for m in METRICS if m[0] in keys]
    head = "| setting | seeds | " + " | ".join(c[1] for c in cols) + " |"
    lines = [head, "|---|---|" + "---|" * len(cols)]
    for s in names:
        row = summary[s]
        cells = []
        for key, _, _, fmt, _ in cols:
            c = row["metrics"].get(key)
            if c is None:
                cells.append("-")
                continue
            text = fmt_interval(c, fmt)
            if with_diff and "vs_interp" in c:
                text += "<br>Δ " + fmt_interval(c["vs_interp"], fmt, signed=True)
            cells.append(text)
        seeds = ",".join(map(str, row["seeds"])) or "-"
        lines.append(f"| {s} | {seeds} | " + " | ".join(cells) + " |")
    return lines


def beats(cell, higher):
    """'yes' when the paired difference interval is on the better side of 0, 'no' on the worse, else 'undecided'."""
    lo, hi = cell["ci95"]
    if (lo > 0) if higher else (hi < 0):
        return "better"
    if (hi < 0) if higher else (lo > 0):
        return "worse"
    return "undecided"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evals", required=True)
    ap.add_argument("--logs", required=True)
    ap.add_argument("--command", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--json", required=True)
    args = ap.parse_args()
    whole, patches = load(args.evals, False), load(args.evals, True)
    if "interp" not in whole:
        raise SystemExit(f"ablation_table: {args.evals} has no interp.json (the reference baseline)")
    sw, sp = summarise(whole), summarise(patches)
    runs = sorted({RUN_FILES[(s, seed)] for s, r in whole.items() for seed in r if seed >= 0})
    train = {r: training_stats(args.logs, r) for r in runs}
    comparisons = {}
    for a, b in (("swd", "cd"), ("swd", "emd"), ("emd", "cd")):
        if a in whole and b in whole:
            comparisons[f"{a} - {b}"] = {
                "whole": {k: paired(whole, a, b, k) for k in ("f", "dropped")},
                "patches": {k: paired(patches, a, b, k) for k in ("f", "dropped")}}
    rev = revision()
    scans = sorted({u for u in next(iter(whole["interp"].values()))})
    lines = ["# The loss ablation at scale: the reference upsampler on held-out KITTI scans", "",
             f"Made by `{args.command}` at revision `{rev}` from `{args.evals}` and the logs in `{args.logs}`.", "",
             f"Held out: KITTI {', '.join(scans)} (decimated to their even rings, upsampled 2x, scored against the full scan "
             f"with `pcdist evaluate`; whole scans: {whole_emd_scope(args.evals)}). Metres, nothing normalised. Each cell: mean over seeds and held-out scans (a scan's "
             "patches averaged first), and its 95 % two-way bootstrap interval (seeds and scans resampled independently, "
             "a scan's patches together: scripts/scene_intervals.py); Δ: the paired difference "
             "to `interp` on the same units, with its interval. Higher is better for F and recall, lower for the distances.", "",
             "## Whole scans", ""]
    main_settings = [s for s in order(whole) if not s.startswith(("swd-", "emd-", "paper-"))]
    study = [s for s in order(whole) if s.startswith(("swd", "emd"))]
    paper = [s for s in order(whole) if s.startswith("paper-") or s in ("duplicate", "interp")]
    lines += table(sw, main_settings, [m[0] for m in METRICS], True)
    lines += ["", f"## Patch protocol ({sp['interp']['units']} patches)", ""]
    lines += table(sp, main_settings, ["f", "dropped", "kept", "cd", "hd", "emd", "swd"], True)
    lines += ["", "## SWD study and approximate EMD (seed 0 unless stated; whole scans)", "",
              "swd: p = 1, 100 projections, new directions every step, cosine learning-rate decay (the ablation's "
              "setting); each row below changes one thing. emd-loose: the auction stopped at a 5 % gap bound instead "
              "of 0.1 %.", ""]
    lines += table(sw, ["interp"] + study, ["f", "dropped", "cd", "emd", "swd"], True)
    if len(paper) > 2:
        lines += ["", "## The paper's network (offsets on the duplicated input, base duplicate; whole scans)", ""]
        lines += table(sw, paper, ["f", "dropped", "cd", "emd", "swd"], True)
    if comparisons:
        lines += ["", "## Loss against loss (paired: same held-out unit, same seed number)", "",
                  "| comparison | whole: Δ F@0.1 | whole: Δ dropped R@0.1 | patches: Δ F@0.1 | patches: Δ dropped R@0.1 |",
                  "|---|---|---|---|---|"]
        for name, c in comparisons.items():
            lines.append(f"| {name} | " + " | ".join(fmt_interval(c[part][k], "{:.3f}", True)
                                                     for part in ("whole", "patches") for k in ("f", "dropped")) + " |")
    lines += ["", "## Training", "",
              "| run | epochs | steps | steps/s (median) | last train loss | training s | loss options |",
              "|---|---|---|---|---|---|---|"]
    for r in runs:
        t = train[r]
        if t:
            lines.append(f"| {r} | {t['epochs']} | {t['steps']} | {t['steps_per_second']:.2f} | {t['last_train_loss']:.5g} | "
                         f"{t['seconds']:.0f} | {json.dumps(t['loss_options']) if t['loss_options'] else '-'} |")
    verdict = []
    for s in [x for x in order(whole) if x not in BASELINES]:
        for part, summary in (("whole scans", sw), ("patches", sp)):
            c, ref = summary[s]["metrics"], summary["interp"]["metrics"]
            apart = {k: "yes" if c[k]["ci95"][0] > ref[k]["ci95"][1] else "no" for k in ("f", "dropped")}
            verdict.append(f"{s} vs interp on {part}: F@0.1 {beats(c['f']['vs_interp'], True)}, dropped R@0.1 "
                           f"{beats(c['dropped']['vs_interp'], True)} (paired); its unpaired interval wholly above "
                           f"interp's: F@0.1 {apart['f']}, dropped R@0.1 {apart['dropped']}")
    for name, c in comparisons.items():
        verdict.append(f"{name}: dropped R@0.1 {beats(c['whole']['dropped'], True)} on whole scans, "
                       f"{beats(c['patches']['dropped'], True)} on patches")
    lines += ["", "## Automatic reading (better / worse: the paired interval lies wholly on that side of 0; otherwise "
              "undecided)", ""]
    lines += ["- " + v for v in verdict]
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(args.json, "w") as f:
        json.dump({"revision": rev, "command": args.command, "provenance": provenance(seed=0), "whole": sw, "patches": sp, "comparisons": comparisons,
                   "training": train, "reading": verdict}, f, indent=1)
    print(f"wrote {args.out} {args.json}")


if __name__ == "__main__":
    main()

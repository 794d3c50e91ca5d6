#!/usr/bin/python3
"""results/comparison_study.{md,json}: the comparison study (scripts/train_comparison.sh, scored by
scripts/comparison.sh), per test set and scoring protocol.

    /usr/bin/python3 scripts/comparison_study_table.py --evals DIR --logs DIR --patch P --command C --out X.md --json X.json

--evals holds <set>/<method>.json (whole scans) and <set>/<method>_native.json (native patches: one row per patch,
named <scan>_<k>), the `pcdist evaluate` data-set reports. Methods: duplicate, interp, the networks' runs
<network>-<base>-<features>-s<seed>, the ring refiner's ring-<loss>-s<seed>, and the loss study's <paper|reference>-<loss>-s<seed>
(scripts/train_network_losses.sh); a setting is a method without its seed. Every number is the mean over seeds and test scans (a scan's patches averaged first) with its 95 % two-way
percentile-bootstrap interval over scans and seeds (scripts/scene_intervals.py). Paired differences A - B are taken
on the same scan and patch, and between two trained settings on the seed numbers both have (seed s of A against
seed s of B), before the bootstrap; a baseline is set against every seed. The ranking agreement checks the paper's pairwise
orderings (its table: lower is better for CD, HD, EMD and SWD) on the published inputs (base duplicate, xyz): an
ordering holds when the paired interval excludes 0 on the paper's side, is reversed when it excludes 0 on the other,
and is undecided otherwise.
"""
import argparse
import itertools
import json
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_intervals  # noqa: E402
import table_support  # noqa: E402

# (key, label, path in a scan's row, higher is better, digits)
METRICS = [
    ("f01", "F@0.1", ("fscore", "0.1", "f"), True, 3),
    ("dropped_r01", "dropped-ring recall@0.1", ("dropped_rings", "recall", "0.1"), True, 3),
    ("cd", "CD (m²)", ("cd",), False, 4),
    ("hd", "HD (m)", ("hd",), False, 2),
    ("emd", "EMD (m)", ("emd",), False, 3),
    ("swd", "SWD (m)", ("swd",), False, 4),
    ("fidelity_new", "scan-line fidelity, new rings (beam spacings)", ("scanline_fidelity", "dropped_rings", "mean"), False, 3),
]
SET_ORDER = ["kitti", "hdl64", "waymo64", "hdl32"]
SET_LABEL = {"kitti": "real KITTI (test split)", "hdl64": "simulated HDL-64E (the trained sensor)",
             "waymo64": "simulated Waymo-like 64 beams (an unseen sensor)", "hdl32": "simulated HDL-32E-like (an unseen sensor)"}
NETWORKS = {"punet": "PU-Net (EMD + repulsion)", "3pu": "3PU, one 2x unit (counter-outlier CD)",
            "pugan": "PU-GAN (LSGAN + EMD + uniform + repulsion)", "ours": "the paper's network (reference network, SWD)"}
CELLS = [("duplicate", "xyz"), ("duplicate", "sensor"), ("interp", "xyz"), ("interp", "sensor")]
PUBLISHED = ("duplicate", "xyz")  # what every network of the paper's table was given
# The paper's table (2x, 8192-point KITTI patches): CD, HD, EMD, SWD; lower is better.
PAPER = {"punet": (0.5272, 1.2627, 0.3851, 15.4002), "3pu": (0.1172, 0.4151, 0.2740, 5.2078),
         "pugan": (0.0426, 0.1892, 0.2504, 1.3553), "ours": (0.0435, 0.1694, 0.0775, 1.1742)}
PAPER_METRICS = ["cd", "hd", "emd", "swd"]
NETWORK_RUN = re.compile(r"^(?P<net>ours|punet|3pu|pugan)-(?P<base>duplicate|interp)-(?P<features>xyz|sensor)-s(?P<seed>\d+)$")
REFINER_RUN = re.compile(r"^ring-(?P<loss>.+)-s(?P<seed>\d+)$")
# the loss study on patch networks (scripts/train_network_losses.sh): each network with each loss
LOSS_RUN = re.compile(r"^(?P<net>paper|reference)-(?P<loss>cd|emd|swd)-s(?P<seed>\d+)$")
LOSS_NETWORKS = {"paper": "the paper's network (base duplicate, xyz)", "reference": "the reference network (base interp, sensor features)"}
LOSS_LABEL = {"cd": "CD", "emd": "auction EMD", "swd": "SWD p = 1"}


def setting_of(method):
    """(setting, seed) of a method name; seed -1 for the baselines."""
    m = NETWORK_RUN.match(method) or REFINER_RUN.match(method) or LOSS_RUN.match(method)
    if m:
        return method[:method.rindex("-s")], int(m["seed"])
    return method, -1


def label_of(setting):
    m = re.match(r"^(ours|punet|3pu|pugan)-(duplicate|interp)-(xyz|sensor)$", setting)
    if m:
        return f"{NETWORKS[m[1]]}, base {m[2]}, {m[3]}"
    if setting.startswith("ring-"):
        return f"beyond the paper: ring refiner trained with {setting[5:]} (the loss study's choice on validation)"
    m = re.match(r"^(paper|reference)-(cd|emd|swd)$", setting)
    if m:
        return f"{LOSS_NETWORKS[m[1]]} trained with {LOSS_LABEL[m[2]]} (learning rate chosen on validation)"
    return {"duplicate": "duplicate (input repeated)", "interp": "interp (range-image interpolation)"}.get(setting, setting)


def order_key(setting):
    m = re.match(r"^(ours|punet|3pu|pugan)-(duplicate|interp)-(xyz|sensor)$", setting)
    if m:
        return (1, CELLS.index((m[2], m[3])), list(NETWORKS).index(m[1]))
    m = re.match(r"^(paper|reference)-(cd|emd|swd)$", setting)
    if m:
        return (3, list(LOSS_NETWORKS).index(m[1]), list(LOSS_LABEL).index(m[2]))
    return (0 if setting in ("duplicate", "interp") else 2, 0, setting)


def cube(reports, scans, path, native):
    """(seeds, scans, units) values of `path` from the seeds' reports; a native report's rows <scan>_<k> are the
    units of <scan>. NaN where missing."""
    rows = []
    for rep in reports:
        per_scan = {s: {} for s in scans}
        for row in rep["scans"]:
            scan, unit = (row["name"].rsplit("_", 1) if native else (row["name"], "0"))
            v = table_support.get(row, path)
            if scan in per_scan:
                per_scan[scan][int(unit)] = np.nan if v is None else float(v)
        rows.append(per_scan)
    units = max([1] + [len(u) for r in rows for u in r.values()])
    out = np.full((len(reports), len(scans), units), np.nan)
    for i, r in enumerate(rows):
        for j, s in enumerate(scans):
            for k, v in r[s].items():
                out[i, j, k] = v
    return out


def paired(values, a, b, key):
    """The paired interval of setting a - setting b on `key`: on the same scans and patches, and for two trained
    settings on the seed numbers both have (a seed is paired with the same seed number; None when they share none).
    A baseline (one deterministic row) is set against every seed row."""
    va, vb = values[a][key], values[b][key]
    sa, sb = values[a]["seeds"], values[b]["seeds"]
    if sa != [-1] and sb != [-1]:
        common = sorted(set(sa) & set(sb))
        if not common:
            return None
        va, vb = va[[sa.index(x) for x in common]], vb[[sb.index(x) for x in common]]
    return scene_intervals.paired_interval(va, vb)


def verdict(diff, paper_sign):
    """'holds', 'reversed' or 'undecided' for the paper's sign of A - B (-1: A lower) and our paired interval."""
    lo, hi = diff["ci95"]
    if hi < 0 or lo > 0:
        return "holds" if np.sign(diff["mean"]) == paper_sign else "reversed"
    return "undecided"


def steps_of(logs, method):
    """A run's training from its log: steps, seconds, and its validation F@0.1 per epoch (best and last), which says
    whether the budget stopped it while validation was still improving."""
    path = os.path.join(logs, f"{method}.pt.jsonl")
    if not os.path.exists(path):
        return None
    steps, seconds, val = None, None, {}
    with open(path) as f:
        for line in f:
            if line.strip():
                row = json.loads(line)
                steps = row.get("step", steps)
                seconds = row.get("seconds", seconds)
                f01 = (row.get("val") or {}).get("f_0.1", row.get("val_f"))
                if "epoch" in row and f01 is not None:
                    val[row["epoch"]] = f01
    out = {"steps": steps, "seconds": seconds}
    if val:
        best = max(val, key=lambda e: (val[e], -e))
        last = max(val)
        out.update({"val_f_best": val[best], "best_epoch": best, "val_f_last": val[last], "last_epoch": last})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ("--evals", "--logs", "--command", "--out", "--json"):
        ap.add_argument(name, required=True)
    ap.add_argument("--patch", type=int, required=True, help="low points per native patch")
    a = ap.parse_args()
    sets = [s for s in SET_ORDER if os.path.isdir(os.path.join(a.evals, s))]
    if not sets:
        sys.exit(f"comparison_study_table: no test-set folders ({', '.join(SET_ORDER)}) in {a.evals}")
    report = {"revision": table_support.revision(), "command": a.command, "provenance": table_support.provenance(),
              "patch_points": a.patch, "sets": {}}
    lines = ["# The comparison study: every network given the same inputs, budget and seeds", "",
             f"Made by `{a.command}` at revision `{report['revision']}` from `{a.evals}` and the training logs in `{a.logs}`.", "",
             "Each network was trained with its published objective in a 2 x 2 design of what it is given (base duplicate: "
             "its published output; base interp: new points as offsets on the interp baseline, starting at it; xyz, or xyz "
             "and each point's direction and log distance to the sensor), at one budget for all (`bash scripts/train_comparison.sh`). "
             "Two protocols, reported apart. Native patches: each test scan cut into non-overlapping patches of "
             f"{a.patch} low-resolution points (about {2 * a.patch} ground-truth points; every point goes to the patch of its "
             "nearest low-resolution point, `pcdist partition`); a network runs on each 1024-point tile of a patch alone, "
             "as in training (`pcdist upsample run --native-patches`), while duplicate, interp and the ring refiner upsample "
             "the whole scan and their output is cut the same way. Whole scans: each method upsamples the whole scan; a "
             "network tiles it with overlapping patches and keeps each output point from one of them. Each cell: mean over "
             "seeds and test scans (a scan's patches averaged first) with its 95 % two-way bootstrap interval over scans and "
             "seeds; Δ: paired differences on the same scans and patches.", ""]
    for s in sets:
        folder = os.path.join(a.evals, s)
        files = sorted(f[:-5] for f in os.listdir(folder) if f.endswith(".json"))
        methods = [f for f in files if not f.endswith("_native")]
        if "interp" not in methods:
            sys.exit(f"comparison_study_table: {folder} has no interp.json (the reference baseline)")
        settings = {}
        for m in methods:
            setting, seed = setting_of(m)
            settings.setdefault(setting, []).append((seed, m))
        ordered = sorted(settings, key=order_key)
        entry = {"label": SET_LABEL[s], "settings": {}}
        lines += [f"## {SET_LABEL[s]}", ""]
        for protocol, native in (("native", True), ("whole", False)):
            suffix = "_native" if native else ""
            reports = {m: table_support.read_json(os.path.join(folder, f"{m}{suffix}.json")) for m in methods
                       if os.path.exists(os.path.join(folder, f"{m}{suffix}.json"))}
            scans = sorted({row["name"].rsplit("_", 1)[0] if native else row["name"] for row in reports["interp"]["scans"]})
            values = {}  # setting -> metric -> cube
            for st in ordered:
                runs = [(seed, m) for seed, m in sorted(settings[st]) if m in reports]
                if runs:
                    values[st] = {k: cube([reports[m] for _, m in runs], scans, path, native) for k, _, path, _, _ in METRICS}
                    values[st]["seeds"] = [seed for seed, _ in runs]
            units = int(np.sum(np.isfinite(values["interp"]["f01"][0])))
            title = (f"native patches ({units} patches of {a.patch} low points in {len(scans)} scans)" if native
                     else f"whole scans ({len(scans)} scans)")
            lines += [f"### {title}", "", "| method | seeds | " + " | ".join(m[1] for m in METRICS) + " |",
                      "|---|---|" + "---|" * len(METRICS)]
            for st, vals in values.items():
                seeds = [seed for seed in vals["seeds"] if seed >= 0]
                cells = {k: scene_intervals.interval(vals[k]) for k, *_ in METRICS}
                diffs = {k: paired(values, st, "interp", k) for k, *_ in METRICS} if st != "interp" else {}
                entry["settings"].setdefault(st, {"label": label_of(st), "seeds": seeds})[protocol] = {"metrics": cells, "vs_interp": diffs}
                text = [table_support.interval_text(cells[k], d) + (f"<br>Δ interp {table_support.interval_text(diffs[k], d, True)}" if diffs else "") for k, _, _, _, d in METRICS]
                lines.append(f"| {label_of(st)} | {','.join(map(str, seeds)) or '-'} | " + " | ".join(text) + " |")
            # every pair of networks given the same inputs
            pairs = []
            for base, features in CELLS:
                nets = [n for n in NETWORKS if f"{n}-{base}-{features}" in values]
                for x, y in itertools.combinations(nets, 2):
                    pairs.append((f"{x}-{base}-{features}", f"{y}-{base}-{features}"))
            for net in LOSS_NETWORKS:  # the loss study: every two losses on one network
                losses = [loss for loss in LOSS_LABEL if f"{net}-{loss}" in values]
                pairs += [(f"{net}-{x}", f"{net}-{y}") for x, y in itertools.combinations(losses, 2)]
            if pairs:
                lines += ["", f"Paired differences between networks given the same inputs, and between losses on one network "
                          f"({protocol}): A - B", "",
                          "| A | B | " + " | ".join(m[1] for m in METRICS) + " |", "|---|---|" + "---|" * len(METRICS)]
                entry.setdefault("pairs", {})[protocol] = {}
                for x, y in pairs:
                    d = {k: paired(values, x, y, k) for k, *_ in METRICS}
                    entry["pairs"][protocol][f"{x} - {y}"] = d
                    lines.append(f"| {label_of(x)} | {label_of(y)} | " + " | ".join(table_support.interval_text(d[k], dg, True) for k, _, _, _, dg in METRICS) + " |")
            if native:
                published = {n: f"{n}-{PUBLISHED[0]}-{PUBLISHED[1]}" for n in PAPER}
                have = [n for n in PAPER if published[n] in values]
                rows = []
                for x, y in itertools.combinations(have, 2):
                    for k in PAPER_METRICS:
                        i = PAPER_METRICS.index(k)
                        paper_sign = np.sign(PAPER[x][i] - PAPER[y][i])
                        d = paired(values, published[x], published[y], k)
                        if d is None:
                            continue
                        rows.append({"a": x, "b": y, "metric": k, "paper": "lower" if paper_sign < 0 else "higher",
                                     "here": d, "verdict": verdict(d, paper_sign)})
                entry["ranking"] = rows
                if have:
                    lines += ["", "Beside the paper's table (2x, 8192-point KITTI patches; its values copied, ours the means above on "
                              "the published inputs). Only the orderings compare: the paper's networks are full width and trained "
                              "for hundreds of epochs on a GPU, on other scans, with its own EMD and SWD.", "",
                              "| network | paper CD | paper HD | paper EMD | paper SWD | here CD (m²) | here HD (m) | here EMD (m) | here SWD (m) |",
                              "|---|---|---|---|---|---|---|---|---|"]
                    for n in have:
                        here = [scene_intervals.interval(values[published[n]][k])["mean"] for k in PAPER_METRICS]
                        lines.append(f"| {NETWORKS[n]} | " + " | ".join(f"{v:.4f}" for v in PAPER[n]) + " | "
                                     + " | ".join(f"{v:.4f}" for v in here) + " |")
                if rows:
                    held = sum(r["verdict"] == "holds" for r in rows)
                    lines += ["", f"The paper's orderings on these patches (published inputs: base duplicate, xyz): {held} of "
                              f"{len(rows)} hold", "", "| A | B | metric | the paper: A is | A - B here | verdict |", "|---|---|---|---|---|---|"]
                    for r in rows:
                        digits = next(m[4] for m in METRICS if m[0] == r["metric"])
                        lines.append(f"| {r['a']} | {r['b']} | {r['metric']} | {r['paper']} | {table_support.interval_text(r['here'], digits, True)} | {r['verdict']} |")
            lines.append("")
        report["sets"][s] = entry
    runs = sorted(f[:-len(".pt.jsonl")] for f in os.listdir(a.logs) if f.endswith(".pt.jsonl")) if os.path.isdir(a.logs) else []
    report["training"] = {r: steps_of(a.logs, r) for r in runs}
    if runs:
        lines += ["## Training", "", "Validation F@0.1 on the validation split's patches (`val` of the logs), at the best epoch and the "
                  "last: a best epoch before the last means validation had stopped improving within the budget.", "",
                  "| run | steps | hours (one CPU thread) | steps/s | validation F@0.1: best (epoch) | last (epoch) |",
                  "|---|---|---|---|---|---|"]
        for r in runs:
            t = report["training"][r]
            if t and t["steps"] and t["seconds"]:
                val = (f"{t['val_f_best']:.3f} ({t['best_epoch']}) | {t['val_f_last']:.3f} ({t['last_epoch']})"
                       if "val_f_best" in t else "- | -")
                lines.append(f"| {r} | {t['steps']} | {t['seconds'] / 3600:.2f} | {t['steps'] / t['seconds']:.3f} | {val} |")
    with open(a.out, "w") as f:
        f.write("\n".join(lines).rstrip("\n") + "\n")
    with open(a.json, "w") as f:
        json.dump(report, f, indent=1)
    print(f"comparison_study_table: wrote {a.out} and {a.json}")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Markdown summary of sensitivity runs: which metric reacts first, and whether that holds up.

    /usr/bin/python3 sensitivity/summarize.py results/sensitivity > results/sensitivity/summary.md

For every JSON written by `pcdist sensitivity` in the folder: the normalised gain at the first
non-zero level (`first_gain`, see sensitivity/INDICES.md) per metric, the metric with the
largest one, and the level at which each metric reaches half its maximum gain.
"""
import glob
import json
import os
import sys


def fmt(v, digits=3):
    return "-" if v is None else f"{v:.{digits}g}"


def main(folder):
    runs = []
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        d = json.load(open(path))
        if "indices" not in d:
            continue
        runs.append((os.path.basename(path)[:-5], d))
    if not runs:
        sys.exit(f"summarize: no sensitivity JSON in {folder}")
    print("Made by `bash scripts/sensitivity.sh` (`sensitivity/summarize.py`).")
    print()
    variants = sorted({d["params"].get("sinkhorn") or "biased" for _, d in runs if "sinkhorn" in d["metrics"]})
    print("**First-level response**: normalised gain (mu_1 - mu_0) / (max mu - mu_0) at the first non-zero level;")
    print("higher = reacts more strongly to the smallest perturbation (the paper's claim for SWD). "
          "**first**: the metric with the largest value. It depends on each sweep's range (`--max`): see "
          "`ranking_vs_range.md`. Sinkhorn: " + " and ".join(variants) +
          (" (the divergence S_eps, 0 at no perturbation)" if variants == ["debiased"] else "") + ".")
    print()
    names = []  # every metric of any run, in the order the runs report them (pcdist's report order)
    for _, d in runs:
        names += [m for m in d["metrics"] if m not in names]
    print("| run | perturbation | input | N | seed | L | first level | " + " | ".join(names) + " | first |")
    print("|---|---|---|---|---|---|---|" + "---|" * len(names) + "---|")
    for name, d in runs:
        gains = {m: d["indices"][m]["first_gain"] for m in d["metrics"]}
        best = max((m for m in gains if gains[m] is not None), key=lambda m: gains[m])
        params = d["params"]
        proj = params["metric_settings"].get("swd", {}).get("projections", "-")
        inp = "simulated" if d["input"].startswith("simulate") else os.path.basename(d["input"])
        cells = [fmt(gains.get(m)) if m in gains else "" for m in names]
        print(f"| {name} | {d['perturbation']} | {inp} | {d['points']} | {params['seed']} | {proj} | "
              f"{fmt(d['levels'][1])} | " + " | ".join(cells) + f" | **{best}** |")
    print()
    print("**Half-maximum level** (level at which the gain reaches 1/2; lower = earlier):")
    print()
    print("| run | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for name, d in runs:
        cells = [fmt(d["indices"][m]["half_max_level"]) if m in d["indices"] else "" for m in names]
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/sensitivity")

#!/usr/bin/python3
"""results/calibration.md and results/calibration.csv from `pcdist calibrate --out results/calibration.json`.

    /usr/bin/python3 scripts/calibration_table.py results/calibration.json --command "..." \
        --md results/calibration.md --csv results/calibration.csv

Two tables per protocol (whole scans, patches), mean over the scans:
  1. the raw score of each metric for each corruption (metres; CD and the Sinkhorn divergence in m^2, SGW m^4);
  2. the same as a ratio to the score of "input duplicated" (the trivial baseline that copies the kept lines and
     recovers none): below 1 = the metric rates the corruption better than copying the input, above 1 = worse.
     F-score and dropped-ring recall enter as errors (1 - F, 1 - recall) so that lower is better everywhere.
The CSVs (the plot's input, plots/calibration.gp) hold table 2: --csv X.csv writes X_whole.csv and X_patches.csv.
"""
import argparse
import csv
import json

import table_support
from table_support import get, revision

METRICS = [  # (column, json path, is a "higher is better" score turned into 1 - x)
    ("CD", ("cd",), False),
    ("HD", ("hd",), False),
    ("EMD", ("emd",), False),
    ("Sinkhorn div.", ("sinkhorn_divergence",), False),
    ("SWD", ("swd",), False),
    ("SGW", ("sgw",), False),
    ("1 - F@0.1", ("fscore", "0.1", "f"), True),
    ("1 - dropped R@0.1", ("dropped_rings", "recall", "0.1"), True),
    ("range MAE", ("range_mae",), False),
]


def score(per_scan, path, complement):
    values = [get(v, path) for v in per_scan.values()]
    values = [v for v in values if v is not None]
    if not values:
        return None
    mean = sum(values) / len(values)
    return 1.0 - mean if complement else mean


def tables(data, protocol):
    block = data[protocol]
    raw, ratio = [], []
    base = {m[0]: score(block["duplicate"], m[1], m[2]) for m in METRICS}
    for case in data["cases"]:
        per_scan = block[case["name"]]
        row = [score(per_scan, m[1], m[2]) for m in METRICS]
        raw.append((case, row))
        ratio.append((case, [None if v is None or not base[m[0]] else v / base[m[0]] for v, m in zip(row, METRICS)]))
    return raw, ratio


def fmt(v, digits=3):
    return "-" if v is None else f"{v:.{digits}g}"


def markdown(title, rows):
    out = [f"**{title}**", "", "| corruption | " + " | ".join(m[0] for m in METRICS) + " |",
           "|---|" + "---|" * len(METRICS)]
    for case, row in rows:
        out.append(f"| {case['description']} (`{case['name']}`) | " + " | ".join(fmt(v) for v in row) + " |")
    return out


def ranks(title, raw):
    rows = [(case, row) for case, row in raw if case["name"] != "truth"]
    columns = []
    for k in range(len(METRICS)):
        values = sorted(set(row[k] for _, row in rows if row[k] is not None))
        columns.append({v: 1 + sum(1 for w in values if w < v) for v in values})
    ranked = [(case, [None if row[k] is None else columns[k][row[k]] for k in range(len(METRICS))]) for case, row in rows]
    out = [f"**{title}**", "", "| corruption | " + " | ".join(m[0] for m in METRICS) + " |", "|---|" + "---|" * len(METRICS)]
    for case, row in ranked:
        out.append(f"| `{case['name']}` | " + " | ".join("-" if v is None else str(v) for v in row) + " |")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("json")
    ap.add_argument("--command", required=True)
    ap.add_argument("--md", required=True)
    ap.add_argument("--csv", required=True)
    a = ap.parse_args()

    with open(a.json) as f:
        data = json.load(f)
    pp = data["patch_protocol"]
    emd_scope = table_support.emd_scope(data["emd_points"])
    lines = ["# Metric calibration", "",
             f"Made by `{a.command}` at revision `{revision()}`. Ground truth: {', '.join(data['scans'])} "
             f"(held out from every training run); rings from firing order, the 2x task keeps the even rings. "
             f"Whole scans, and the patch protocol ({pp['patches_per_scan']} patches of {pp['points']} ground-truth "
             f"points per scan, a {pp['margin_m']} m border band masked). Mean over the scans. "
             f"{emd_scope}, the Sinkhorn divergence (debiased, blur 0.1 m, eps = 0.02 m^2; "
             f"'-' where it did not converge within {data.get('sinkhorn_max_iterations', 1000)} iterations) and SGW on at most {data['ot_points']} points: larger sides are subsampled with one seed for "
             "both, so equal-size clouds keep the same rows. The range MAE is over cells hit in both images, so the "
             "duplicated input (which hits only the kept rows, exactly) scores 0 and its ratio is undefined (-); "
             "the ranks (table 3) order every corruption per metric.", ""]
    rows_csv = []
    for protocol, label in (("whole", "whole scans"), ("patches", "patches")):
        if not data.get(protocol):
            continue
        raw, ratio = tables(data, protocol)
        lines += markdown(f"Scores, {label}", raw) + [""]
        lines += markdown(f"Ratio to the score of the duplicated input, {label} (< 1: rated better than copying the "
                          f"input)", ratio) + [""]
        lines += ranks(f"Rank of each corruption per metric, {label} (1 = rated closest to the ground truth; "
                       f"the ground truth itself left out)", raw) + [""]
        for index, (case, row) in enumerate(ratio):
            rows_csv.append([protocol, index, case["name"]] + ["NaN" if v is None else f"{v:.6g}" for v in row])
    with open(a.md, "w") as f:
        f.write("\n".join(lines))
    written = []
    for protocol in ("whole", "patches"):
        path = a.csv.replace(".csv", f"_{protocol}.csv")
        with open(path, "w", newline="") as f:
            w = csv.writer(f, delimiter=" ")
            w.writerow(["protocol", "index", "case"] + [m[0].replace(" ", "_") for m in METRICS])
            w.writerows(r for r in rows_csv if r[0] == protocol)
        written.append(path)
    print(f"wrote {a.md} {' '.join(written)}")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""One upsampling table from `pcdist evaluate --pred-dir ... --format json` outputs, one file per method.

    /usr/bin/python3 scripts/upsampling_table.py --title T --command C --out results/X.md [--json X.json] A.json B.json ...

Each row is a method (the JSON's "method"), each cell the mean over scans with its 95 % percentile bootstrap
interval over scans in brackets (scripts/scene_intervals.py: scans resampled, a scan's patches together, from
the JSON's per-scan values); --json writes the cells with their per-scan rows. Columns: F-score@0.1 m, dropped-ring recall@0.1 m, kept-ring
recall@0.1 m, CD (m^2), HD (m), EMD (m), SWD (m), range MAE (m), voxel IoU, ring balance on the dropped rings.
The table names the revision of the working tree it was made from (git describe, "-dirty" when it has changes).
"""
import argparse
import json

import numpy as np

from scene_intervals import RESAMPLES, SEED, interval, per_scan_rows
from table_support import get, revision

COLUMNS = [
    ("F@0.1", ("fscore", "0.1", "f"), "{:.3f}"),
    ("dropped R@0.1", ("dropped_rings", "recall", "0.1"), "{:.3f}"),
    ("kept R@0.1", ("kept_rings", "recall", "0.1"), "{:.3f}"),
    ("CD (m²)", ("cd",), "{:.4f}"),
    ("HD (m)", ("hd",), "{:.2f}"),
    ("EMD (m)", ("emd",), "{:.3f}"),
    ("SWD (m)", ("swd",), "{:.3f}"),
    ("range MAE (m)", ("range_mae",), "{:.3f}"),
    ("voxel IoU", ("voxel", "iou"), "{:.3f}"),
    ("dropped-ring balance", ("ring_balance", "dropped"), "{:.2f}"),
]


def scan_values(result, path):
    """scans x units array of one column: a scan's own value, or its patches' where it has none (NaN: missing)."""
    rows = []
    for scan in result["scans"]:
        items = [scan] if get(scan, path) is not None else scan.get("patches", [])
        rows.append([v if v is not None else np.nan for v in (get(x, path) for x in items)] or [np.nan])
    width = max(len(r) for r in rows)
    return np.array([r + [np.nan] * (width - len(r)) for r in rows], dtype=float)


def summary(result, path):
    """{"mean", "ci95", "per_scan"} of one column over the result's scans, or None when no scan has it."""
    values = scan_values(result, path)
    if np.all(np.isnan(values)):
        return None
    c = interval(values[None, :, :])
    return {"mean": c["mean"], "ci95": c["ci95"],
            "per_scan": per_scan_rows(values[None, :, :], [s["name"] for s in result["scans"]])}


def cell(c, fmt, scans):
    if c is None:
        return "-"
    text = fmt.format(c["mean"])
    if scans > 1:
        text += " [" + fmt.format(c["ci95"][0]) + ", " + fmt.format(c["ci95"][1]) + "]"
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--title", required=True)
    ap.add_argument("--command", required=True, help="the command that made the inputs (named in the table)")
    ap.add_argument("--note", default="", help="a paragraph under the table")
    ap.add_argument("--out", required=True)
    ap.add_argument("--json", help="also write the cells, with their per-scan rows, here")
    ap.add_argument("inputs", nargs="+")
    args = ap.parse_args()
    results = []
    for path in args.inputs:
        with open(path) as f:
            results.append(json.load(f))
    first = results[0]
    lines = [f"# {args.title}", "",
             f"Made by `{args.command}` at revision `{revision()}` from {', '.join('`' + p + '`' for p in args.inputs)}.", "",
             f"{first['count']} scans ({', '.join(s['name'] for s in first['scans'])}); mean over scans and, in brackets, "
             f"the 95 % percentile bootstrap interval over scans ({RESAMPLES} resamples, seed {SEED}). Metres, nothing normalised; {first['conventions']['masked']}; "
             f"ring split: {first['conventions']['ring_split']}. Higher is better for F, recall and IoU, lower for the "
             "distances and the MAE; ring balance 1 is right (the input duplicated gives 0 on the dropped rings).", "",
             "| method | " + " | ".join(c[0] for c in COLUMNS) + " |",
             "|---|" + "---|" * len(COLUMNS)]
    cells = {}
    for r in results:
        cells[r["method"]] = {c[0]: summary(r, c[1]) for c in COLUMNS}
        lines.append(f"| {r['method']} | " + " | ".join(cell(cells[r["method"]][c[0]], c[2], len(r["scans"]))
                                                      for c in COLUMNS) + " |")
    if args.note:
        lines += ["", args.note]
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"revision": revision(), "command": args.command, "inputs": args.inputs, "methods": cells}, f, indent=1)
    print(f"wrote {args.out}" + (f" {args.json}" if args.json else ""))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""One upsampling table from `pcdist evaluate --pred-dir ... --format json` outputs, one file per method.

    /usr/bin/python3 scripts/upsampling_table.py --title T --command C --out results/X.md A.json B.json ...

Each row is a method (the JSON's "method"), each cell the mean over scans with its 95 % bootstrap interval
(the JSON's "ci95") underneath in brackets. Columns: F-score@0.1 m, dropped-ring recall@0.1 m, kept-ring
recall@0.1 m, CD (m^2), HD (m), EMD (m), SWD (m), range MAE (m), voxel IoU, ring balance on the dropped rings.
The table names the revision of the working tree it was made from (git describe, "-dirty" when it has changes).
"""
import argparse
import json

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


def cell(result, path, fmt):
    mean, ci = get(result["mean"], path), get(result["ci95"], path)
    if mean is None:
        return "-"
    text = fmt.format(mean)
    if ci is not None and result["count"] > 1:
        text += " [" + fmt.format(ci[0]) + ", " + fmt.format(ci[1]) + "]"
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--title", required=True)
    ap.add_argument("--command", required=True, help="the command that made the inputs (named in the table)")
    ap.add_argument("--note", default="", help="a paragraph under the table")
    ap.add_argument("--out", required=True)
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
             f"the {first['interval']}. Metres, nothing normalised; {first['conventions']['masked']}; "
             f"ring split: {first['conventions']['ring_split']}. Higher is better for F, recall and IoU, lower for the "
             "distances and the MAE; ring balance 1 is right (the input duplicated gives 0 on the dropped rings).", "",
             "| method | " + " | ".join(c[0] for c in COLUMNS) + " |",
             "|---|" + "---|" * len(COLUMNS)]
    for r in results:
        lines.append(f"| {r['method']} | " + " | ".join(cell(r, c[1], c[2]) for c in COLUMNS) + " |")
    if args.note:
        lines += ["", args.note]
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

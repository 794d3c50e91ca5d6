#!/usr/bin/python3
"""Which metric responds first to jitter, as a function of the sweep range.

    /usr/bin/python3 scripts/sensitivity_ranking.py [--pcdist build/cli/pcdist] [--kitti ../shared/data/kitti]
        [--work build/sensitivity-ranking] [--out results/sensitivity/ranking_vs_range.md]
        [--plot plots/sensitivity_ranking_vs_range.png] [--reuse | --from-json results/sensitivity/ranking_vs_range.json]

(scripts/sensitivity_ranking.sh runs it with the defaults.) For every patch and every range V it runs
`pcdist sensitivity --perturbation jitter --points 1024 --max V --metrics cd,hd,emd,swd,sgw` (otherwise the
sweep's defaults: 21 levels, so the first non-zero level is V / 20, 3 repeats; Sinkhorn, debiased, only in the
11-level sweep --levels 11 --max 0.2 on the KITTI patches, for time) and reads
each metric's `first_response` nu_1 = mu_1 / max_k mu_k (sensitivity/INDICES.md). The leader of a
sweep is the metric with the largest nu_1. Two families of ranges: V in metres (0.01 ... 0.5), and V as a
fraction f of the patch's radius (the distance from its centre to its farthest point), V = f r.

Patches (nothing here is tuned to them): the held-out KITTI scans of the protocol (000006, 000007: held out
from every training run) with patch seeds 0 and 1, and the simulated streets 7 and 8 (held out from every
training run) and 9 and 10 (used by none). Without KITTI, only the simulated patches.

Writes the sweeps' JSON into --work (scratch), the table --out (markdown), the per-sweep values next to it
(--out with .json), and the figure --plot (PNG, and an SVG beside it). --from-json rebuilds the table and the
figure from the per-sweep values of an earlier run (the committed JSON) without running a sweep.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gnuplot_figure  # noqa: E402  (scripts/, not a package)
import table_support  # noqa: E402

RANGES = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5]
# Sinkhorn (the debiased divergence) is left out of the range grid for time (it is ~70 % of a sweep's cost, 3x for
# the debiased value's three solves); it is quadratic in sigma at small jitter, so its nu_1 is the smallest of all
# (checked, with every metric, by the 11-level sweeps below and by scripts/sensitivity.sh).
ALL_METRICS = []  # what "all" means, in report order: `pcdist metrics --format json` (set in main)
METRICS = []      # ALL_METRICS without sinkhorn
POINTS = 1024
SIM_STREETS = [7, 8, 9, 10]
KITTI_SCANS = ["000006", "000007"]
KITTI_SEEDS = [0, 1]
FAMILIES = [("metres", "V [m]"), ("radius", "V / patch radius")]


def patches(kitti):
    out = [{"source": "simulated", "name": f"sim street {s}", "tag": f"sim{s}", "args": ["--simulate", "--seed", str(s)]}
           for s in SIM_STREETS]
    if kitti:
        for scan in KITTI_SCANS:
            for seed in KITTI_SEEDS:
                out.append({"source": "KITTI", "name": f"KITTI {scan} seed {seed}", "tag": f"kitti{scan}_s{seed}",
                            "args": ["--input", os.path.join(kitti, scan + ".bin"), "--seed", str(seed)]})
    return out


def sweep(args, patch, family, value, vmax, levels=21, metrics=None):
    metrics = metrics or METRICS
    path = os.path.join(args.work, f"{patch['tag']}_{family}{value:g}{'' if levels == 21 else f'_K{levels}'}.json")
    if not (args.reuse and os.path.exists(path)):
        cmd = [args.pcdist, "sensitivity", "--perturbation", "jitter", *patch["args"], "--points", str(POINTS),
               "--levels", str(levels), "--max", repr(vmax), "--metrics", ",".join(metrics), "--out", path]
        subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
    d = json.load(open(path))
    nu1 = {m: d["indices"][m]["first_response"] for m in metrics}
    leader = max((m for m in metrics if nu1[m] is not None), key=lambda m: nu1[m])
    return {"patch": patch["name"], "source": patch["source"], "family": family, "value": value,
            "max_m": d["params"]["max"], "radius_m": d["params"]["patch"]["radius"], "first_level_m": d["levels"][1],
            "sinkhorn": d["params"].get("sinkhorn"), "first_response": nu1, "leader": leader,
            "seconds": d["params"]["seconds"], "command": d["command"]}


def fmt(v):
    return f"{v:.3g}"


def summary_rows(runs, source, family):
    rows = []
    for value in RANGES:
        sel = [r for r in runs if r["source"] == source and r["family"] == family and r["value"] == value]
        if not sel:
            continue
        counts = {m: sum(r["leader"] == m for r in sel) for m in METRICS}
        stats = {}
        for m in METRICS:
            v = sorted(r["first_response"][m] for r in sel)
            stats[m] = (statistics.median(v), v[0], v[-1])
        majority = max(METRICS, key=lambda m: (counts[m], stats[m][0]))
        rows.append({"value": value, "n": len(sel), "counts": counts, "stats": stats, "majority": majority,
                     "radius": (min(r["radius_m"] for r in sel), max(r["radius_m"] for r in sel)),
                     "max_m": (min(r["max_m"] for r in sel), max(r["max_m"] for r in sel))})
    return rows


def crossovers(rows, unit):
    """Where the leader (in most patches) changes: the bracketing ranges, and the V where the medians of the two
    leaders' nu_1 cross, interpolated linearly in log V between them."""
    out = []
    for a, b in zip(rows, rows[1:]):
        if a["majority"] != b["majority"]:
            ma, mb = a["majority"], b["majority"]
            da = a["stats"][ma][0] - a["stats"][mb][0]
            db = b["stats"][ma][0] - b["stats"][mb][0]
            at = ""
            if da > 0 > db:
                t = da / (da - db)
                at = f", medians cross at ~{fmt(math.exp(math.log(a['value']) + t * (math.log(b['value']) - math.log(a['value']))))} {unit}"
            out.append(f"between {fmt(a['value'])} and {fmt(b['value'])} {unit} ({ma.upper()} -> {mb.upper()}{at})")
    return out


def patch_changes(runs, source, family, unit):
    """Per patch: the leader at each range, and where it first leaves the smallest range's leader."""
    lines = []
    for name in dict.fromkeys(r["patch"] for r in runs if r["source"] == source):
        sel = sorted((r for r in runs if r["patch"] == name and r["family"] == family), key=lambda r: r["value"])
        seq = " ".join(r["leader"].upper() for r in sel)
        change = next((f"{fmt(a['value'])}-{fmt(b['value'])} {unit}" for a, b in zip(sel, sel[1:])
                       if b["leader"] != sel[0]["leader"]), "none")
        lines.append(f"| {name} | {fmt(sel[0]['radius_m'])} | {seq} | {change} |")
    return lines


def table(rows, family):
    unit = "m" if family == "metres" else "r"
    head = ("| V [m] | V / r | first level [m] |" if family == "metres" else "| V / r | V [m] | first level [m] |")
    lines = [head + " " + " | ".join(m.upper() for m in METRICS) + " | leader (k of n) |",
             "|---|---|---|" + "---|" * len(METRICS) + "---|"]
    for row in rows:
        lo, hi = row["radius"]
        if family == "metres":
            first = f"| {fmt(row['value'])} | {fmt(row['value'] / hi)}-{fmt(row['value'] / lo)} | {fmt(row['value'] / 20)} |"
        else:
            a, b = row["max_m"]
            first = f"| {fmt(row['value'])} | {fmt(a)}-{fmt(b)} | {fmt(a / 20)}-{fmt(b / 20)} |"
        cells = []
        for m in METRICS:
            med, vmin, vmax = row["stats"][m]
            k = row["counts"][m]
            cell = f"{med:.3f} [{vmin:.3f}, {vmax:.3f}]"
            cells.append(f"**{cell}** ({k})" if k else cell)
        maj = row["majority"]
        lines.append(first + " " + " | ".join(cells) + f" | {maj.upper()} ({row['counts'][maj]} of {row['n']}) |")
    return lines, unit


def write_plot(args, runs, sources):
    """The figure --plot (PNG) and an SVG beside it: nu_1 against the sweep range V, one panel per patch source
    and range family; V is a continuous parameter, so each metric's medians are joined (bars: min-max)."""
    os.makedirs(args.work, exist_ok=True)
    dat = os.path.join(args.work, "ranking_vs_range.dat")
    blocks = []
    with open(dat, "w") as f:
        for source in sources:
            for family, _ in FAMILIES:
                rows = summary_rows(runs, source, family)
                for m in METRICS:
                    f.write(f"# {source} {family} {m}: value median min max\n")
                    for row in rows:
                        med, vmin, vmax = row["stats"][m]
                        f.write(f"{row['value']} {med} {vmin} {vmax}\n")
                    f.write("\n\n")
                blocks.append((source, family))
    panels = []
    for i, (source, family) in enumerate(blocks):
        xlabel = "sweep range V [m] (log scale)" if family == "metres" else "sweep range V / patch radius r (log scale)"
        unit_name = "metres" if family == "metres" else "patch radii"
        plots = ", ".join(
            f"'{dat}' index {i * len(METRICS) + j} using ($1*{1.0 + 0.03 * (j - 2.5):.3f}):2:3:4 with yerrorlines "
            f"lw 2 pt marker('{m}') ps 1.0 lc rgb colour('{m}') title '{m.upper()}'" for j, m in enumerate(METRICS))
        panels.append(f"set title '{source} patches ({POINTS} points), range in {unit_name}'; set xlabel '{xlabel}'; "
                      f"plot {plots}")
    body = [
        "load 'plots/palette.gp'",
        f"set multiplot layout {len(sources)},2 title 'Jitter: first-level normalised response ν₁ = μ₁ / "
        "maxₖ μₖ (median over patches, bars: min-max) against the sweep range V; first level = V / 20'",
        "set logscale x", "set grid", "set key right top box opaque", "set yrange [0:*]", "set xrange [0.007:0.7]",
        "set ylabel 'ν₁ (unitless)'", *panels, "unset multiplot"]
    gnuplot_figure.write_png_and_svg(args.plot, 640 * 2, 480 * len(sources), body)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--pcdist", default=os.environ.get("PCDIST_BUILD_DIR", "build") + "/cli/pcdist")
    p.add_argument("--kitti", default=os.environ.get("PCDIST_KITTI_DIR", "../shared/data/kitti"))
    p.add_argument("--work", default="build/sensitivity-ranking")
    p.add_argument("--out", default="results/sensitivity/ranking_vs_range.md")
    p.add_argument("--plot", default="plots/sensitivity_ranking_vs_range.png")
    p.add_argument("--reuse", action="store_true", help="read sweeps already in --work instead of rerunning them")
    p.add_argument("--from-json", metavar="JSON",
                   help="rebuild the table and the figure from the per-sweep values of an earlier run, running no sweep")
    args = p.parse_args()
    start = time.time()
    if args.from_json:
        with open(args.from_json) as f:
            earlier = json.load(f)
        runs = earlier["runs"]
        eleven = earlier.get("eleven_levels", earlier.get("issue_configuration", []))
        METRICS[:] = earlier["metrics"]
        ALL_METRICS[:] = list(eleven[0]["first_response"]) if eleven else METRICS
        sweep_seconds = earlier["sweep_seconds"]
        numbers_provenance = earlier.get("provenance", {"revision": earlier["revision"]})
    else:
        ALL_METRICS[:] = table_support.metric_names(args.pcdist)
        METRICS[:] = [m for m in ALL_METRICS if m != "sinkhorn"]
        os.makedirs(args.work, exist_ok=True)
        kitti = args.kitti if all(os.path.exists(os.path.join(args.kitti, s + ".bin")) for s in KITTI_SCANS) else None
        if not kitti:
            print(f"sensitivity_ranking: no KITTI {', '.join(KITTI_SCANS)} in {args.kitti}: simulated patches only",
                  file=sys.stderr)
        runs = []
        for patch in patches(kitti):
            radius = None
            for family, _ in FAMILIES:
                for value in RANGES:
                    vmax = value if family == "metres" else value * radius
                    runs.append(sweep(args, patch, family, value, vmax))
                    radius = runs[-1]["radius_m"]
        # the 11-level sweep: levels 0, 0.02, ..., 0.2 m on the held-out KITTI patches, every metric
        eleven = [sweep(args, patch, "metres", 0.2, 0.2, levels=11, metrics=ALL_METRICS) for patch in patches(kitti)
                  if patch["source"] == "KITTI"]
        sweep_seconds = sum(r["seconds"] for r in runs + eleven)
        numbers_provenance = table_support.provenance(args.pcdist)
    seconds = time.time() - start
    sources = [s for s in ("simulated", "KITTI") if any(r["source"] == s for r in runs)]
    revision = table_support.revision()
    if args.from_json:
        origin = (f"; the table and figure rebuilt with `--from-json {args.from_json}` from the per-sweep values of the "
                  f"run at revision `{numbers_provenance.get('revision')}`")
    elif args.reuse:
        origin = f"; the sweeps were read back (--reuse) from {args.work}, written by an earlier run"
    else:
        origin = ""

    n = {s: len({r["patch"] for r in runs if r["source"] == s}) for s in sources}
    lines = [
        "**Which metric responds first to jitter, against the sweep range**",
        "",
        f"Made by `bash scripts/sensitivity_ranking.sh` (`scripts/sensitivity_ranking.py`) at revision `{revision}`; "
        f"{len(runs) + len(eleven)} sweeps, {sweep_seconds:.0f} s of sweep time (the sweeps' own `params.seconds`, summed)"
        f"{origin}.",
        "",
        f"**Sweeps**: `pcdist sensitivity --perturbation jitter --points {POINTS} --max V` with the sweep's other "
        f"defaults: 21 levels 0, V/20, ..., V (the first non-zero level is V/20), 3 repeats; metrics "
        f"{', '.join(m.upper() for m in METRICS)} (`--metrics {','.join(METRICS)}`). Every metric is 0 at level 0, so the "
        "normalised curves start at 0. Sinkhorn is left out of the grid for time (with the debiased divergence, "
        "three solves, it is ~70 % of a sweep's metric time); the 11-level sweeps at the end include it.",
        "",
        "**First-responding metric (leader)** of a sweep: the metric with the largest first-level normalised "
        "response nu_1 = mu_1 / max_k mu_k (`first_response` in sensitivity/INDICES.md; mu_k = mean over the "
        "repeats at level k; equal to `first_gain` here since mu_0 = 0). It says which metric has covered the "
        "largest fraction of its range-V response at V/20, so it depends on V: the metrics' curves have "
        "different shapes, and V sets both the first level and the normaliser.",
        "",
        "**Patches** (nothing tuned to them): " + "; ".join(
            f"{s}: {', '.join(dict.fromkeys(r['patch'] for r in runs if r['source'] == s))}" for s in sources) +
        ". Simulated streets 7 and 8 are the held-out streets of the training protocol and 9 and 10 are in no "
        "training set; KITTI 000006 and 000007 are the held-out scans (000000-000005 train the upsamplers and "
        "are not used here); the patch seed picks the centre. r = the patch radius (centre to farthest point).",
        "",
        "Each cell: nu_1 median [min, max] over the patches; in bold with (k) where that metric leads in k of "
        f"the n patches. **leader**: the metric that leads in most patches, ties broken by the larger median (n = {', '.join(f'{n[s]} {s}' for s in sources)}).",
    ]
    crosses = {}
    for source in sources:
        for family, _ in FAMILIES:
            rows = summary_rows(runs, source, family)
            body, unit = table(rows, family)
            crosses[(source, family)] = crossovers(rows, "m" if family == "metres" else "r")
            lines += ["", f"#### {source} patches, V in {'metres' if family == 'metres' else 'units of the patch radius r'}",
                      "", *body, "",
                      "Crossover (the leader changes): " + ("; ".join(crosses[(source, family)]) or "none in this range") + ".",
                      "", "| patch | r [m] | leader at " + ", ".join(fmt(v) for v in RANGES) +
                      f" {'m' if family == 'metres' else 'r'} | first change |", "|---|---|---|---|",
                      *patch_changes(runs, source, family, "m" if family == "metres" else "r")]
    if eleven:
        lines += ["", "#### The 11-level sweep, every metric: KITTI patches, levels 0, 0.02, ..., 0.2 m (`--levels 11 --max 0.2`)", "",
                  "| patch | " + " | ".join(m.upper() for m in ALL_METRICS) + " | leader |",
                  "|---|" + "---|" * len(ALL_METRICS) + "---|"]
        lines += [f"| {r['patch']} | " + " | ".join(f"{r['first_response'][m]:.3f}" for m in ALL_METRICS) +
                  f" | {r['leader'].upper()} |" for r in eleven]
    lines += ["", f"Figure: `{args.plot}`. Per-sweep values and commands: `{os.path.splitext(args.out)[0]}.json`.", ""]
    with open(args.out, "w") as f:
        f.write("\n".join(lines))
    with open(os.path.splitext(args.out)[0] + ".json", "w") as f:
        json.dump({"revision": revision, "provenance": numbers_provenance, "made_by": "bash scripts/sensitivity_ranking.sh", "ranges": RANGES,
                   "metrics": METRICS, "points": POINTS, "sweep_seconds": sweep_seconds,
                   "crossovers": {f"{s} {fam}": c for (s, fam), c in crosses.items()}, "runs": runs,
                   "eleven_levels": eleven}, f, indent=1)
    write_plot(args, runs, sources)
    print(f"sensitivity_ranking: {len(runs) + len(eleven)} sweeps in {seconds:.0f} s; wrote {args.out}, "
          f"{os.path.splitext(args.out)[0]}.json, {args.plot}", file=sys.stderr)


if __name__ == "__main__":
    main()

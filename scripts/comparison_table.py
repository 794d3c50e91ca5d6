#!/usr/bin/python3
"""The paper's comparison table: PU-Net, 3PU, PU-GAN and ours next to the interp and duplicate baselines.

    /usr/bin/python3 scripts/comparison_table.py --evals DIR --logs DIR --pcdist BIN --command C --out X.md --json X.json
        [--timing-from EARLIER.json]

--evals holds the `pcdist evaluate` outputs scripts/evaluate_ablation.sh writes (<method>.json: whole held-out
scans; <method>_patches.json: the paper's protocol, 8192-point patches), methods named `<setting>` (a committed
seed-0 model) or `<setting>-s<seed>`: cd and swd (the reference network trained with CD, the ablation's best loss,
and with SWD), ring (the ring refiner), punet, 3pu, pugan. Forward time and parameters come from
`pcdist upsample bench` (one 1024-point patch, one thread, median of 5), or with --timing-from from the `timing`
of an earlier table's JSON (to rebuild a committed table from its committed evaluations without timing anything
again). Statistics as scripts/ablation_table.py: mean over seeds and held-out scans, 95 % two-way bootstrap
intervals over seeds and scans (scripts/scene_intervals.py: a scan's patches resampled together), paired
differences to interp; the JSON keeps each cell's per-scan rows.
"""
import argparse
import json
import subprocess

from ablation_table import METRICS, RUN_FILES, fmt_interval, load, summarise, training_stats, whole_emd_scope
from table_support import provenance, revision

# setting -> (row label, architecture for `pcdist upsample bench`, the paper's row)
METHODS = {
    "duplicate": ("duplicate (input repeated)", None, None),
    "interp": ("interp (range-image interpolation)", None, None),
    "punet": ("PU-Net (EMD + repulsion)", "punet", "PU-Net"),
    "3pu": ("3PU, one 2x unit (counter-outlier CD)", "3pu", "3PU"),
    "pugan": ("PU-GAN (LSGAN + EMD + uniform + repulsion)", "pugan", "PU-GAN"),
    "cd": ("ours: reference network, CD (the ablation's best loss)", "points", None),
    "swd": ("ours: reference network, SWD (the paper's loss)", "points", "ours"),
    "ring": ("ours: ring refiner", None, None),
}
# The paper's Table (2x on 8192-point KITTI patches): CD, HD, EMD, SWD.
PAPER = {"PU-Net": (0.5272, 1.2627, 0.3851, 15.4002), "3PU": (0.1172, 0.4151, 0.2740, 5.2078),
         "PU-GAN": (0.0426, 0.1892, 0.2504, 1.3553), "ours": (0.0435, 0.1694, 0.0775, 1.1742)}
COLUMNS = ["cd", "hd", "emd", "swd", "f", "dropped", "kept", "range_mae"]


def bench(pcdist, model):
    out = subprocess.run([pcdist, "upsample", "bench", "--config", "reference", "--model", model, "--points", "1024",
                          "--threads", "1", "--repeats", "5", "--format", "json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def rows(summary, settings, timing, steps, with_diff):
    cols = [m for m in METRICS if m[0] in COLUMNS and any(m[0] in summary[s]["metrics"] for s in settings)]
    lines = ["| method | seeds | steps | parameters | forward s | " + " | ".join(c[1] for c in cols) + " |",
             "|---|---|---|---|---|" + "---|" * len(cols)]
    for s in settings:
        row, t = summary[s], timing.get(s)
        cells = []
        for key, _, _, fmt, _ in cols:
            c = row["metrics"].get(key)
            text = "-" if c is None else fmt_interval(c, fmt)
            if c is not None and with_diff and "vs_interp" in c:
                text += "<br>Δ " + fmt_interval(c["vs_interp"], fmt, signed=True)
            cells.append(text)
        params = f"{t['parameters']:,}" if t else "-"
        forward = f"{t['forward_seconds']:.3f}" if t else "-"
        lines.append(f"| {METHODS[s][0]} | {','.join(map(str, row['seeds'])) or '-'} | {steps.get(s, '-')} | {params} | {forward} | "
                     + " | ".join(cells) + " |")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ("--evals", "--logs", "--pcdist", "--command", "--out", "--json"):
        ap.add_argument(name, required=True)
    ap.add_argument("--timing-from", help="take parameters and forward times from this earlier table's JSON")
    args = ap.parse_args()
    whole, patches = load(args.evals, False), load(args.evals, True)
    if "interp" not in whole:
        raise SystemExit(f"comparison_table: {args.evals} has no interp.json (the reference baseline)")
    settings = [s for s in METHODS if s in whole]
    missing = [s for s in ("punet", "3pu", "pugan", "cd", "swd") if s not in whole]
    sw, sp = summarise({s: whole[s] for s in settings}), summarise({s: patches[s] for s in settings})
    timing = {}
    earlier = json.load(open(args.timing_from)) if args.timing_from else None
    for s in settings:
        arch = METHODS[s][1]
        if arch and earlier is not None:
            timing[s] = earlier["timing"][s]
        elif arch:
            b = bench(args.pcdist, arch)
            timing[s] = {"parameters": b["parameters"], "megabytes": b["megabytes"], "forward_seconds": b["forward_seconds"]}
    timed = (f" (these: from `{args.timing_from}`, made at revision `{earlier['revision']}`)" if earlier is not None else "")
    runs = sorted({RUN_FILES[(s, seed)] for s in settings for seed in whole[s] if seed >= 0})
    train = {r: training_stats(args.logs, r) for r in runs}
    steps = {}  # per setting: its runs' optimisation steps ("a-b" when they differ)
    for s in settings:
        counts = sorted({train[RUN_FILES[(s, seed)]]["steps"] for seed in whole[s] if seed >= 0
                         and train.get(RUN_FILES[(s, seed)])})
        if s == "ring":  # trained by its own schedule (40 epochs of per-point samples), not 864 patch steps
            steps[s] = "own schedule"
        elif counts:
            steps[s] = str(counts[0]) if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    rev = revision()
    logged = [t for t in train.values() if t]
    splits = sorted({json.dumps(t["splits"], sort_keys=True) for t in logged if t.get("splits")})
    if splits:  # the training logs name their data and the splits file (by content hash) and split
        data = ", ".join(sorted({f"`{t['data']}`" for t in logged if t.get("data")}))
        named = ", ".join(f"the {json.loads(x)['train']} split of splits file {json.loads(x)['file_hash']}" for x in splits)
        data_text = f"{data}, {named}"
    else:  # logs from before named splits: the last two scans of each source were held out
        data_text = "KITTI 000000-000005 + simulated streets 1-6"
    scans = sorted(next(iter(whole["interp"].values())).keys())
    n_patches = sp["interp"]["units"]
    lines = ["# The comparison table: PU-Net, 3PU, PU-GAN and ours on held-out KITTI scans", "",
             f"Made by `{args.command}` at revision `{rev}` from `{args.evals}` and the training logs in `{args.logs}`.", "",
             f"Held out: KITTI {', '.join(scans)}, decimated to their even rings and upsampled 2x by each method "
             "(`pcdist upsample run`, whole-scan tiling of 1024-point patches), scored against the full scan with "
             f"`pcdist evaluate` (whole scans: {whole_emd_scope(args.evals)}). Every network was trained by the same protocol: config `reference`, the same data "
             f"({data_text}), 864 optimisation steps of 4 patches (1024 -> 2048 points), "
             "Adam 1e-3 with cosine decay over the 864 steps, each with its own published objective; a run stopped "
             "earlier by the time budget shows its steps (column `steps`) and is not comparable in budget (scripts/train_comparison.sh; ours: "
             "scripts/train_ablation.sh). Metres. Each cell: mean over seeds and held-out scans with its 95 % two-way "
             "bootstrap interval (seeds and scans resampled, a scan's patches together); Δ: the paired difference to interp. Parameters: those used at inference (PU-GAN's "
             "discriminator excluded); forward s: one 1024-point patch, one CPU thread, median of 5 "
             f"(`pcdist upsample bench --config reference --model NAME --points 1024 --threads 1`){timed}.", ""]
    if missing:
        lines += [f"Not in this table (no evaluation found): {', '.join(missing)}.", ""]
    lines += [f"## The paper's protocol: 8192-point patches ({n_patches} held-out patches)", ""]
    lines += rows(sp, settings, timing, steps, True)
    lines += ["", "## Whole scans", ""]
    lines += rows(sw, settings, timing, steps, True)
    lines += ["", "## Beside the paper's numbers (8192-point patches)", "",
              "The paper's values are copied from its table; ours are the patch-protocol means above. We assume the "
              "paper reports metres on unnormalised patches: its CD and EMD have the magnitude of ours in metres "
              "(interp: CD 0.04 m², EMD 0.18 m), which no unit-sphere normalisation would give. Its SWD is 10-70x "
              "ours, by a ratio that differs per method, and cannot be reconciled with ours (p = 1, mean over 100 "
              "directions): it is not comparable, and "
              "neither are the absolute values in general (other KITTI scans, the paper's full-width networks trained "
              "for 2000 epochs on a GPU, its own EMD and SWD implementations). What can be compared is the ranking.", "",
              "| method | paper CD | paper HD | paper EMD | paper SWD | here CD (m²) | here HD (m) | here EMD (m) | here SWD (m) |",
              "|---|---|---|---|---|---|---|---|---|"]
    for s in settings:
        paper = METHODS[s][2]
        if paper:
            p = PAPER[paper]
            here = [sp[s]["metrics"][k]["mean"] for k in ("cd", "hd", "emd", "swd")]
            lines.append(f"| {METHODS[s][0]} | " + " | ".join(f"{v:.4f}" for v in p) + " | "
                         + " | ".join(f"{v:.4f}" for v in here) + " |")
    lines += ["", "## Training", "", "| run | steps | steps/s (median) | last train objective | training s | revision |",
              "|---|---|---|---|---|---|"]
    for r in runs:
        t = train[r]
        if t:
            lines.append(f"| {r} | {t['steps']} | {t['steps_per_second']:.2f} | {t['last_train_loss']:.5g} | "
                         f"{t['seconds']:.0f} | {t['revision']} |")
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(args.json, "w") as f:
        json.dump({"revision": rev, "command": args.command, "provenance": provenance(seed=0), "held_out": scans, "patches": n_patches,
                   "methods": {s: METHODS[s][0] for s in settings}, "whole": sw, "patches_8192": sp,
                   "timing": timing, "steps": steps, "training": train, "paper": PAPER}, f, indent=1)
    print(f"comparison_table: wrote {args.out} and {args.json}")


if __name__ == "__main__":
    main()

"""results/which_loss.{md,json}: which loss to train a lidar upsampler with, per learner and test set, from the
evaluations scripts/which_loss.sh writes (one `pcdist evaluate` data-set JSON per test set and method) and the
training logs.

Methods: duplicate and interp (no training), and each learner trained with each loss:
  ring refiner   runs <loss>-s<seed> (interp plus a learned per-point correction; the saved epoch is its best
                 on validation, from its stop line);
  paper, reference   runs <paper|reference>-<loss>-s<seed> (the patch networks of scripts/train_network_losses.sh,
                 scored at their last, planned epoch).
Every number is a mean over test scans (and seeds) with its 95 % percentile-bootstrap interval over scans (scenes)
and seeds (scripts/scene_intervals.py); paired differences are taken on the same scan and seed before the
bootstrap; every loss of a learner must have the same seeds. Each learner's "best set loss" is chosen on validation
(the highest mean validation F@0.1 over seeds, from the logs), never on test. JSON: best_on_validation maps each
learner to its best method key (the ring refiner's methods are its loss names, e.g. "emd"; a network's
"<learner>-<loss>", e.g. "paper-cd"); best_set_loss_on_validation is the ring refiner's.
"""
import argparse
import json
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_intervals  # noqa: E402
import table_support  # noqa: E402

# (key, label, path in a scan's row, higher is better)
METRICS = [
    ("f01", "F@0.1", ("fscore", "0.1", "f"), True),
    ("dropped_r01", "dropped-ring recall@0.1", ("dropped_rings", "recall", "0.1"), True),
    ("cd", "CD (m²)", ("cd",), False),
    ("emd", "EMD (m)", ("emd",), False),
    ("range_mae_all", "range MAE, all pixels (m)", ("range_mae_all_pixels",), False),
    ("range_mae", "range MAE, both hit (m)", ("range_mae",), False),
    ("voxel_iou", "voxel IoU@0.1", ("voxel", "iou"), True),
    ("fidelity_new", "scan-line fidelity of the new rings (beam spacings)", ("scanline_fidelity", "dropped_rings", "mean"), False),
]
SET_ORDER = ["kitti", "hdl64", "waymo64", "hdl32"]
SET_LABEL = {"kitti": "real KITTI (test split)", "hdl64": "simulated HDL-64E (seen sensor)",
             "waymo64": "simulated Waymo-like 64 beams (unseen sensor)", "hdl32": "simulated HDL-32E-like (unseen sensor)"}
LOSS_LABEL = {"huber": "Huber to assigned points (supervised; upper bound)", "cd": "Chamfer (CD)", "emd": "auction EMD",
              "swd-p1": "SWD p = 1 (the paper's)", "swd": "SWD p = 1 (the paper's)", "swd-p2": "SWD p = 2", "sinkhorn": "Sinkhorn divergence (blur 0.1 m)",
              "hd": "Hausdorff (HD)"}
LEARNER_LABEL = {"ring": "ring refiner", "paper": "the paper's network", "reference": "reference network"}
LEARNER_ABOUT = {"ring": "the ring refiner (interp plus a learned per-point correction; the epoch chosen on validation)",
                 "paper": "the paper's network (the reference architecture on the paper's input: base duplicate, xyz)",
                 "reference": "the reference network (base interp, sensor features)"}
RUN = re.compile(r"^(?:(?P<learner>paper|reference)-)?(?P<loss>.+)-s(?P<seed>\d+)$")


def read_log(path):
    """A run's start and stop lines and its validation curve [{epoch, val_f, loss}]: the ring refiner logs val_f,
    a patch network val["f_0.1"]."""
    with open(path) as f:
        lines = [json.loads(line) for line in f if line.strip()]
    start = next(line for line in lines if line.get("event") == "start")
    stop = next((line for line in lines if line.get("event") == "stop"), None)
    curve = []
    for line in lines:
        if "epoch" in line and "event" not in line:
            val_f = line.get("val_f", table_support.get(line, ("val", "f_0.1")))
            if val_f is not None:
                curve.append({"epoch": line["epoch"], "val_f": val_f, "loss": line.get("loss")})
    return {"start": start, "stop": stop, "curve": curve, "path": path}


def validation_of(learner, name, runs):
    """The validation summary of one learner x loss over its seeds' logs: the score the saved model had (ring:
    the stop line's best epoch; a patch network: its last epoch, which must be the planned one)."""
    scored, epochs, initial = [], [], []
    for log in runs:
        if learner == "ring":
            if log["stop"] is None:
                sys.exit(f"which_loss_table: a run of {name} has no stop line (unfinished)")
            scored.append(log["stop"]["val_f"])
            epochs.append(log["stop"]["best_epoch"])
        else:
            if not log["curve"] or not table_support.finished(log["path"]):
                sys.exit(f"which_loss_table: a run of {name} has not reached its planned epochs (unfinished)")
            scored.append(log["curve"][-1]["val_f"])
            epochs.append(log["curve"][-1]["epoch"])
        initial.append(log["curve"][0]["val_f"] if log["curve"] and log["curve"][0]["epoch"] == 0 else np.nan)
    options = runs[0]["start"].get("options") or runs[0]["start"].get("config") or {}
    initial_mean = None if np.isnan(initial).any() else float(np.mean(initial))  # None: a log without epoch 0
    return {"val_f": float(np.mean(scored)), "val_f_initial": initial_mean, "epochs_scored": epochs,
            "learning_rate": options.get("learning_rate")}


def method_label(method, groups):
    g = groups.get(method)
    if g is None:
        return method
    loss = LOSS_LABEL.get(g["loss"], g["loss"])
    return loss if g["learner"] == "ring" else f"{LEARNER_LABEL[g['learner']]}: {loss}"


def scan_values(evaluation, names, path):
    """One value per scan of `names` (NaN where missing)."""
    rows = {row["name"]: row for row in evaluation["scans"]}
    out = []
    for n in names:
        v = table_support.get(rows.get(n, {}), path)
        out.append(np.nan if v is None else float(v))
    return np.array(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--evals", required=True, help="folder of <set>/<method>.json")
    ap.add_argument("--logs", required=True, help="folder of <run>.pt.jsonl training logs")
    ap.add_argument("--command", required=True)
    ap.add_argument("--factor", type=int, default=2, help="the k x task the evaluations score (one ring in k kept)")
    ap.add_argument("--range-images", default="default",
                    help="default (evaluate's 64 x 2048) or sensor (each set's sensor grid; KITTI: TULIP's 64 x 1024)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--check", action="store_true",
                    help="only check the logs (every run finished, the same seeds for every loss of a learner) and exit")
    a = ap.parse_args()

    logs = {}
    for f in sorted(os.listdir(a.logs)):
        if f.endswith(".pt.jsonl"):
            logs[f[:-len(".pt.jsonl")]] = read_log(os.path.join(a.logs, f))
    groups = {}  # method (ring: <loss>; networks: <learner>-<loss>) -> {learner, loss, runs: {seed: run}}
    for run in logs:
        m = RUN.match(run)
        if m:
            learner = m["learner"] or "ring"
            method = m["loss"] if learner == "ring" else f"{learner}-{m['loss']}"
            g = groups.setdefault(method, {"learner": learner, "loss": m["loss"], "runs": {}})
            g["runs"][int(m["seed"])] = run
    loss_order = list(LOSS_LABEL)
    methods = sorted(groups, key=lambda k: (list(LEARNER_LABEL).index(groups[k]["learner"]),
                                            loss_order.index(groups[k]["loss"]) if groups[k]["loss"] in loss_order
                                            else len(loss_order), groups[k]["loss"]))
    if not methods:
        sys.exit(f"which_loss_table: no [<paper|reference>-]<loss>-s<seed>.pt.jsonl logs in {a.logs}")
    learners = [learner for learner in LEARNER_LABEL if any(groups[k]["learner"] == learner for k in methods)]

    validation = {}
    for method in methods:
        g = groups[method]
        validation[method] = validation_of(g["learner"], method, [logs[r] for r in g["runs"].values()])
        validation[method].update(learner=g["learner"], loss=g["loss"], seeds=sorted(g["runs"]))
    # paired differences pair runs by seed, and the best loss is chosen over the same seeds: every loss of a
    # learner must have the same ones
    for learner in learners:
        seeds = {k: validation[k]["seeds"] for k in methods if groups[k]["learner"] == learner}
        if len({tuple(v) for v in seeds.values()}) > 1:
            sys.exit(f"which_loss_table: the {LEARNER_LABEL[learner]}'s losses have different seeds ("
                     + "; ".join(f"{k}: {' '.join(map(str, v))}" for k, v in seeds.items())
                     + "): every loss of a learner needs the same seeds")
    best = {}  # learner -> the method of its best set loss (Huber is supervision, not a set loss)
    for learner in learners:
        candidates = [k for k in methods if groups[k]["learner"] == learner and groups[k]["loss"] != "huber"]
        if candidates:
            best[learner] = max(candidates, key=lambda k: validation[k]["val_f"])
    if a.check:
        print(f"which_loss_table: {len(logs)} logs, {len(methods)} learner x loss groups: ready", file=sys.stderr)
        return
    sets = [s for s in SET_ORDER if os.path.isdir(os.path.join(a.evals, s))]
    if not sets:
        sys.exit(f"which_loss_table: no test-set folders ({', '.join(SET_ORDER)}) in {a.evals}")

    task = ("the 2x task (every second ring kept)" if a.factor == 2 else
            f"the {a.factor}x task (one ring in {a.factor} kept, {a.factor - 1} new rings between kept rings; "
            "KITTI's 64 beams from 16)" if a.factor == 4 else f"the {a.factor}x task (one ring in {a.factor} kept)")
    grid = ("range images on each set's sensor grid (KITTI: TULIP's 64 x 1024; `--range-image`)" if a.range_images == "sensor"
            else "range images 64 x 2048")
    report = {"revision": table_support.revision(), "command": a.command, "provenance": table_support.provenance(),
              "factor": a.factor, "range_images": a.range_images,
              "best_set_loss_on_validation": best.get("ring"), "best_on_validation": best,
              "validation": validation, "sets": {}}
    about = "; ".join(LEARNER_ABOUT[learner] for learner in learners)
    bests = "; ".join(f"{LEARNER_LABEL[learner]}: **{LOSS_LABEL.get(groups[k]['loss'], groups[k]['loss'])}**"
                      for learner, k in best.items())
    md = [f"Made by `{a.command}` at revision `{report['revision']}`.", "",
          f"On {task}: each learner trained with each loss on the train split, the learning rate chosen on "
          "the validation split (F@0.1 of the new points), then scored once on each test set. "
          f"Learners: {about}. Mean over test scans and seeds [95 % interval, bootstrap over scans and seeds]. "
          f"Best set loss on validation, per learner: {bests}.", "",
          "| learner | loss | learning rate | seeds | validation F@0.1 | at initialisation (epoch 0) | epochs scored |",
          "|---|---|---|---|---|---|---|"]
    for method in methods:
        v = validation[method]
        md.append(f"| {LEARNER_LABEL[v['learner']]} | {LOSS_LABEL.get(v['loss'], v['loss'])} | {v['learning_rate']:g} | "
                  f"{len(v['seeds'])} | {v['val_f']:.4f} | {'-' if v['val_f_initial'] is None else format(v['val_f_initial'], '.4f')} | {', '.join(map(str, v['epochs_scored']))} |")
    emd_scope = None
    for s in sets:
        interp_eval = table_support.read_json(os.path.join(a.evals, s, "interp.json"))
        emd_scope = table_support.emd_scope_of(interp_eval)
        names = sorted(row["name"] for row in interp_eval["scans"])
        values = {}  # method -> metric -> (seeds, scans)
        for method in ["duplicate", "interp"]:
            e = table_support.read_json(os.path.join(a.evals, s, f"{method}.json"))
            values[method] = {k: scan_values(e, names, p)[None, :] for k, _, p, _ in METRICS}
        for method in methods:
            runs = groups[method]["runs"]
            evals = [table_support.read_json(os.path.join(a.evals, s, f"{runs[seed]}.json")) for seed in sorted(runs)]
            values[method] = {k: np.stack([scan_values(e, names, p) for e in evals]) for k, _, p, _ in METRICS}
        out = {"scans": names, "methods": {}}
        md += ["", f"### {SET_LABEL.get(s, s)}: {len(names)} scans", "",
               "| method | " + " | ".join(label for _, label, _, _ in METRICS) + " |",
               "|---|" + "---|" * len(METRICS)]
        for method in ["duplicate", "interp"] + methods:
            row = {}
            for k, _, _, _ in METRICS:
                row[k] = scene_intervals.interval(values[method][k])
                row[k]["per_scan"] = scene_intervals.per_scan_rows(values[method][k], names)
                if method in groups:
                    row[k]["minus_interp"] = scene_intervals.paired_interval(values[method][k], values["interp"][k])
                    own_best = best.get(groups[method]["learner"])
                    if own_best and method != own_best:
                        row[k]["minus_best_set_loss"] = scene_intervals.paired_interval(values[method][k], values[own_best][k])
            out["methods"][method] = row
            md.append(f"| {method_label(method, groups)} | " +
                      " | ".join(table_support.interval_text(row[k]) for k, _, _, _ in METRICS) + " |")
        md += ["", "Paired differences on the same scans and seeds (minus interp; minus the same learner's best set loss):", "",
               "| method | F@0.1 − interp | dropped recall@0.1 − interp | F@0.1 − best | dropped recall@0.1 − best |",
               "|---|---|---|---|---|"]
        for method in methods:
            row = out["methods"][method]
            vs_best = [table_support.interval_text(row[k]["minus_best_set_loss"]) if "minus_best_set_loss" in row[k] else "-" for k in ("f01", "dropped_r01")]
            md.append(f"| {method_label(method, groups)} | {table_support.interval_text(row['f01']['minus_interp'])} | "
                      f"{table_support.interval_text(row['dropped_r01']['minus_interp'])} | {vs_best[0]} | {vs_best[1]} |")
        report["sets"][s] = out
    md += ["", f"Conventions: `pcdist evaluate` at its defaults (whole scans; {emd_scope}; {grid}). "
           "F@0.1 and recall at 0.1 m; dropped-ring recall over the ground-truth points of the rings the input lacks; "
           "range MAE over all pixels is TULIP's and ILN's number (an empty pixel counts range 0), over both-hit pixels ours; "
           "scan-line fidelity over the predicted points nearest to a dropped ring's line, in beam spacings (0: on a "
           "line; '-': no such point). The KITTI interval spans two scans only. Learning curves: "
           f"{os.path.splitext(a.out)[0]}/logs/."]
    with open(a.out, "w") as f:
        f.write("\n".join(md) + "\n")
    with open(a.json, "w") as f:
        json.dump(report, f, indent=1)
        f.write("\n")
    print(f"which_loss_table: wrote {a.out} and {a.json}", file=sys.stderr)


if __name__ == "__main__":
    main()

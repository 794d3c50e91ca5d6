#!/usr/bin/python3
"""Copies the seed-0 ring refiners of the loss ablation's chosen configurations into results/models/refiner/
and writes its README: the set loss chosen on validation (results/which_loss.json, best_set_loss_on_validation)
and the Huber-supervised refiner (the upper bound), each with its full training log. Both runs must have finished
and come from one code revision; nothing is written otherwise.

    /usr/bin/python3 scripts/publish_refiner_models.py [MODELS_DIR]     (default results/training/refiner-losses/final)
"""
import json
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(__file__))
import table_support  # noqa: E402

OUT = "results/models/refiner"
SCRIPT = "publish_refiner_models"


def start_and_stop(log):
    """The start and stop lines of a finished refiner's log (a refiner always ends with a stop line)."""
    start, stop, _ = table_support.finished_training_log(log, SCRIPT)
    if stop is None:
        sys.exit(f"{SCRIPT}: {log} has no stop line")
    return start, stop


def main(argv):
    models = argv[0] if argv else "results/training/refiner-losses/final"
    with open("results/which_loss.json") as f:
        report = json.load(f)
    best = report["best_set_loss_on_validation"]
    logs = {}  # every run checked before any is written
    for loss in [best, "huber"]:
        src = os.path.join(models, f"{loss}-s0.pt")
        if not os.path.exists(src):
            sys.exit(f"{SCRIPT}: {src} not found (bash scripts/train_refiner_losses.sh final)")
        logs[loss] = start_and_stop(src + ".jsonl")
    table_support.one_revision([start for start, _ in logs.values()], SCRIPT)
    os.makedirs(OUT, exist_ok=True)
    rows = []
    for loss in [best, "huber"]:
        src = os.path.join(models, f"{loss}-s0.pt")
        dst = os.path.join(OUT, f"ring-{loss}.pt")
        shutil.copyfile(src, dst)
        shutil.copyfile(src + ".jsonl", dst + ".jsonl")
        s, stop = logs[loss]
        opts = " ".join(f"--loss-option {k}={str(v).lower()}" for k, v in sorted(s["loss_options"].items()) if k != "regularized")
        loss_flag = "" if loss == "huber" else f" --loss {s['loss']}" + (f" {opts}" if opts else "")
        cmd = (f"pcdist upsample train --model ring --data {s['data']} --splits data/splits.json --train-split train "
               f"--val-split validation{loss_flag} --learning-rate {s['options']['learning_rate']:g} --epochs "
               f"{s['options']['epochs']} --patience {s['options']['patience']} --seed {s['seed']} --threads 1 "
               f"--out ring-{loss}.pt")
        rows.append(f"| `ring-{loss}.pt` | ring refiner, loss `{loss}`, best epoch {stop['best_epoch']} of {stop['epochs']} "
                    f"(validation F@0.1 {stop['val_f']:.4f}, interp {stop['val_f_interp']:.4f}) | `{cmd}` | "
                    f"`{s['revision']}` | {os.path.getsize(dst) / 1e6:.2f} MB |")
    text = ["# Ring refiners of the loss ablation (seed 0)", "",
            f"Copied from `{models}` by `/usr/bin/python3 scripts/publish_refiner_models.py {models}` after "
            "`bash scripts/train_refiner_losses.sh final` and `bash scripts/which_loss.sh`: the set loss chosen on "
            f"validation (`{best}`) and the Huber-supervised refiner. Their test scores: results/which_loss.md. "
            "Each `NAME.pt.jsonl` is the full training log (its first line: revision, data, splits, loss, options).", "",
            "```sh",
            "build/cli/pcdist decimate scan.bin low.bin",
            f"build/cli/pcdist upsample run --model results/models/refiner/ring-{best}.pt low.bin out.bin",
            "```", "",
            "| file | model | command | revision | size |", "|---|---|---|---|---|"] + rows
    with open(os.path.join(OUT, "README.md"), "w") as f:
        f.write("\n".join(text) + "\n")
    print(f"wrote {OUT}/README.md and {len(rows)} models")


if __name__ == "__main__":
    main(sys.argv[1:])

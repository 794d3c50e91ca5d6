#!/usr/bin/python3
"""Exports the models the README shows into results/models/ with a README per folder, from the committed training
state (results/training/, scripts/train_studies.sh) and the choices made on validation, one study at a time:

  losses       results/models/loss-study/<learner>-<loss>.pt: the paper's and the reference network, each with the
               loss it does best with on validation (results/which_loss.json, best_on_validation)
  comparison   results/models/<network>.pt: ours, punet, 3pu, pugan, each at the cell of its 2 x 2 design (base x
               features) with the highest mean validation F@0.1 over its seeds (last epoch); and
               results/models/autoencoder/fcae-<loss>.pt, PointNetFCAE with each loss

    /usr/bin/python3 scripts/publish_models.py losses|comparison [TRAINING]     (default results/training; the
                                                                               binary: PCDIST, default build/cli/pcdist)

Seed 0 of each, through `pcdist upsample export` (no optimiser state), with its full training log beside it. Every
run read must have finished and all of a study must come from one code revision; nothing is written otherwise. The
ring refiner is published by scripts/publish_refiner_models.py (results/models/refiner/). Each README names per
model its architecture, base, inputs, loss, learning rate, steps, how it was chosen, the command that trained it
(the log's provenance), the revision and the size.
"""
import glob
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import table_support  # noqa: E402

OUT = "results/models"
ARCHITECTURE = {"points": "reference architecture", "punet": "PU-Net", "3pu": "3PU (one 2x unit)",
                "pugan": "PU-GAN (generator and discriminator)", "fcae": "PointNetFCAE autoencoder"}
NETWORKS = ["ours", "punet", "3pu", "pugan"]
CELL = re.compile(r"^(?P<net>ours|punet|3pu|pugan)-(?P<cell>(duplicate|interp)-(xyz|sensor))-s(?P<seed>\d+)\.pt\.jsonl$")


def read_log(path):
    """(start line, last epoch line) of a finished run's log; exits naming it when it has not finished."""
    start, _, last = table_support.finished_training_log(path, "publish_models")
    return start, last


def best_cells(comparison):
    """Per network of the comparison: its cell with the highest mean validation F@0.1 over its seeds."""
    scores = {}  # net -> cell -> [val F per seed]
    for path in sorted(glob.glob(os.path.join(comparison, "*.pt.jsonl"))):
        m = CELL.match(os.path.basename(path))
        if m:
            scores.setdefault(m["net"], {}).setdefault(m["cell"], []).append(read_log(path)[1]["val"]["f_0.1"])
    missing = [net for net in NETWORKS if net not in scores]
    if missing:
        sys.exit(f"publish_models: no finished runs of {', '.join(missing)} in {comparison}")
    return {net: max(cells, key=lambda c: sum(cells[c]) / len(cells[c])) for net, cells in scores.items()}, scores


def command_of(start, name):
    """The command of the log's provenance, as a user types it: `pcdist ...`, --out NAME.pt."""
    cmd = list(start["provenance"]["command"])
    cmd[0] = "pcdist"
    if "--out" in cmd:
        cmd[cmd.index("--out") + 1] = f"{name}.pt"
    return " ".join(cmd)


def loss_study(training):
    """(output folder, models, title, what they are) of the loss study's winners on validation."""
    with open("results/which_loss.json") as f:
        best_loss = json.load(f).get("best_on_validation", {})
    models = []  # (published name, run path without .pt, how it was chosen)
    for learner in ("paper", "reference"):
        if learner not in best_loss:
            sys.exit(f"publish_models: results/which_loss.json names no best loss of the {learner} network "
                     "(bash scripts/which_loss.sh)")
        method = best_loss[learner]
        models.append((method, os.path.join(training, "network-losses", "final", f"{method}-s0"),
                       "its best loss on validation (results/which_loss.md)"))
    return (os.path.join(OUT, "loss-study"), models, "Patch networks of the loss study (seed 0)",
            "the paper's network and the reference network, each trained with the loss it does best with on "
            "validation; their test scores are in results/which_loss.md")


def comparison_study(training):
    """(output folder, models, title, what they are) of the comparison's networks at their best cells."""
    cells, scores = best_cells(os.path.join(training, "comparison"))
    models = []
    for net in NETWORKS:
        f = ", ".join(f"{c} {sum(v) / len(v):.4f}" for c, v in sorted(scores[net].items()))
        models.append((net, os.path.join(training, "comparison", f"{net}-{cells[net]}-s0"),
                       f"its best cell on validation (mean F@0.1 over seeds: {f})"))
    for loss in ("cd", "emd", "swd"):
        models.append((f"autoencoder/fcae-{loss}", os.path.join(training, "comparison", f"fcae-{loss}-s0"), "each loss"))
    return (OUT, models, "Pretrained models (seed 0 of the comparison)",
            "each network of the comparison at its best cell on validation and the autoencoder with each loss; their "
            "test scores are in results/comparison_study.md. The ring refiners are in [refiner/](refiner/README.md), "
            "the loss study's patch networks in [loss-study/](loss-study/README.md)")


STUDIES = {"losses": loss_study, "comparison": comparison_study}


def main(argv):
    if not argv or argv[0] not in STUDIES:
        sys.exit("usage: scripts/publish_models.py losses|comparison [TRAINING]")
    training = argv[1] if len(argv) > 1 else "results/training"
    pcdist = os.environ.get("PCDIST", "build/cli/pcdist")
    out, models, title, what_they_are = STUDIES[argv[0]](training)
    logs = {name: read_log(run + ".pt.jsonl") for name, run, _ in models}  # every run checked before any is written
    revision = table_support.one_revision([start for start, _ in logs.values()], "publish_models")
    rows = []
    for name, run, chosen in models:
        start, last = logs[name]
        dst = os.path.join(out, name + ".pt")
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        subprocess.run([pcdist, "upsample", "export", "--model", run + ".pt", "--out", dst], check=True, capture_output=True)
        shutil.copyfile(run + ".pt.jsonl", dst + ".jsonl")
        c = start["config"]
        inputs = "xyz" + (", sensor direction and log distance" if c.get("sensor_features") else "")
        what = (f"{ARCHITECTURE[c.get('model', 'points')]}, base {c['base']}, input {inputs}, loss `{start['loss']}`, "
                f"learning rate {c['learning_rate']:g}, {last['step']} steps ({last['epoch']} epochs of batch {c['batch']}); "
                f"validation F@0.1 {last['val']['f_0.1']:.4f}")
        rows.append(f"| `{name}.pt` | {what} | {chosen} | `{command_of(start, name)}` | `{start['revision']}` | "
                    f"{os.path.getsize(dst) / 1e6:.2f} MB |")
    text = [f"# {title}", "",
            f"Exported from `{training}` by `/usr/bin/python3 scripts/publish_models.py {argv[0]} {training}` (through "
            "`pcdist upsample export`, without their optimiser state), after `bash scripts/train_studies.sh` and "
            f"`bash scripts/which_loss.sh`: {what_they_are}. All come from code revision `{revision}`, trained "
            "on the train split of data/splits.json and chosen on its validation split. Each `NAME.pt.jsonl` is the "
            "model's full training log (its first line: revision, configuration, data, splits, seed).", "",
            "```sh",
            "build/cli/pcdist decimate scan.bin low.bin                                # a 64-ring scan -> its even rings",
            f"build/cli/pcdist upsample run --model {out}/{models[0][0]}.pt low.bin out.bin  # any model here",
            "```", "",
            "| file | model | chosen as | command | revision | size |", "|---|---|---|---|---|---|"] + rows
    with open(os.path.join(out, "README.md"), "w") as f:
        f.write("\n".join(text) + "\n")
    print(f"wrote {out}/README.md and {len(rows)} models")


if __name__ == "__main__":
    main(sys.argv[1:])

"""Chooses a learning rate per loss on validation, from a sweep: for each loss (a run name before its -lr<rate>),
the rate whose seed-0 run reached the highest validation F@0.1. A ring refiner's run (scripts/train_refiner_losses.sh)
reports it on its stop line (its best epoch); a patch network's (scripts/train_network_losses.sh) is scored at its
last epoch, which must be its planned one. Writes WORK/lr_choice.json, which the sweep script's `final` mode reads.

    /usr/bin/python3 scripts/lr_choice.py [WORK]      (default results/training/refiner-losses)
"""
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import table_support  # noqa: E402

RUN = re.compile(r"^(?P<loss>.+)-lr(?P<lr>[0-9.e+-]+)\.pt\.jsonl$")


def main():
    work = sys.argv[1] if len(sys.argv) > 1 else "results/training/refiner-losses"
    sweep = os.path.join(work, "sweep")
    if not os.path.isdir(sweep):
        sys.exit(f"lr_choice: {sweep} not found (run scripts/train_refiner_losses.sh sweep first)")
    runs = {}
    for f in sorted(os.listdir(sweep)):
        m = RUN.match(f)
        if not m:
            continue
        with open(os.path.join(sweep, f)) as log:
            lines = [json.loads(line) for line in log if line.strip()]
        stop = next((line for line in lines if line.get("event") == "stop"), None)
        last = max((line for line in lines if "val" in line and "epoch" in line), key=lambda line: line["epoch"], default=None)
        if stop is not None:
            val_f = stop["val_f"]
        elif last is not None and table_support.finished(os.path.join(sweep, f)):
            val_f = last["val"]["f_0.1"]
        else:
            sys.exit(f"lr_choice: {f} has no stop line and has not reached its planned epochs (the run did not finish)")
        runs.setdefault(m["loss"], {})[m["lr"]] = val_f
    if not runs:
        sys.exit(f"lr_choice: no <loss>-lr<rate>.pt.jsonl logs in {sweep}")
    choice = {}
    for loss, by_lr in runs.items():
        lr = max(by_lr, key=lambda r: (by_lr[r], float(r) == 1e-3, -float(r)))  # ties: the default 1e-3, else the smaller
        choice[loss] = {"learning_rate": float(lr), "val_f": by_lr[lr], "candidates": {r: by_lr[r] for r in sorted(by_lr, key=float)}}
    out = os.path.join(work, "lr_choice.json")
    with open(out, "w") as f:
        json.dump(choice, f, indent=1, sort_keys=True)
        f.write("\n")
    for loss in sorted(choice):
        print(f"{loss}: learning rate {choice[loss]['learning_rate']:g} (validation F@0.1 {choice[loss]['val_f']:.4f}; "
              + ", ".join(f"{r}: {v:.4f}" for r, v in choice[loss]["candidates"].items()) + ")")
    print(f"lr_choice: wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()

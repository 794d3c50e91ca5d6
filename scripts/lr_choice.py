"""Chooses the ring refiner's learning rate per loss on validation, from the sweep of
scripts/train_refiner_losses.sh: for each loss, the rate whose seed-0 run reached the highest validation F@0.1
(its log's stop line). Writes WORK/lr_choice.json, which `train_refiner_losses.sh final` reads.

    /usr/bin/python3 scripts/refiner_lr_choice.py [WORK]      (default build/refiner-losses)
"""
import json
import os
import re
import sys

RUN = re.compile(r"^(?P<loss>.+)-lr(?P<lr>[0-9.e+-]+)\.pt\.jsonl$")


def main():
    work = sys.argv[1] if len(sys.argv) > 1 else "build/refiner-losses"
    sweep = os.path.join(work, "sweep")
    if not os.path.isdir(sweep):
        sys.exit(f"refiner_lr_choice: {sweep} not found (run scripts/train_refiner_losses.sh sweep first)")
    runs = {}
    for f in sorted(os.listdir(sweep)):
        m = RUN.match(f)
        if not m:
            continue
        with open(os.path.join(sweep, f)) as log:
            stop = next((json.loads(line) for line in log if '"event":"stop"' in line), None)
        if stop is None:
            sys.exit(f"refiner_lr_choice: {f} has no stop line (the run did not finish)")
        runs.setdefault(m["loss"], {})[m["lr"]] = stop["val_f"]
    if not runs:
        sys.exit(f"refiner_lr_choice: no <loss>-lr<rate>.pt.jsonl logs in {sweep}")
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
    print(f"refiner_lr_choice: wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Copies the ablation's seed-0 models into results/models/ and writes results/models/README.md.

    /usr/bin/python3 scripts/publish_models.py [WORK]     (WORK default build/ablation-reference)

WORK/<name>-s0.pt (+ .pt.jsonl, the full training log) -> results/models/<name>.pt for cd, emd, swd (the
reference network trained with each loss) and ring (the ring refiner). The README names, per model, the command
that trained it, the code revision, data, seed, size and the training log, all read from the log's start line.
"""
import json
import os
import shutil
import sys

MODELS = {  # published name -> (run in WORK, the train_ablation.sh arguments that made it)
    "cd": ("cd-s0", "--loss cd --seed 0"),
    "emd": ("emd-s0", "--loss emd --seed 0"),
    "swd": ("swd-s0", "--loss swd --seed 0"),
    "ring": ("ring-s0", "--model ring --seed 0"),
}


def start_line(log):
    with open(log) as f:
        for line in f:
            j = json.loads(line)
            if j.get("event") == "start":
                return j
    raise SystemExit(f"publish_models: {log} has no start line")


def main(argv):
    work = argv[0] if argv else "build/ablation-reference"
    out = "results/models"
    os.makedirs(out, exist_ok=True)
    rows = []
    for name, (run, args) in MODELS.items():
        src = os.path.join(work, run + ".pt")
        if not os.path.exists(src):
            raise SystemExit(f"publish_models: {src} not found (train it: bash scripts/train_ablation.sh)")
        shutil.copyfile(src, os.path.join(out, name + ".pt"))
        shutil.copyfile(src + ".jsonl", os.path.join(out, name + ".pt.jsonl"))
        s = start_line(src + ".jsonl")
        size = os.path.getsize(src) / 1e6
        if name == "ring":
            what = f"ring refiner (hidden {s['options']['hidden']}, {s['options']['epochs']} epochs)"
            cmd = f"pcdist upsample train --model ring --data {s['data']} --seed {s['seed']} --threads 1 --out {name}.pt"
        else:
            c = s["config"]
            what = (f"reference network, config `{c['name']}` ({c['patch_points']} -> {2 * c['patch_points']} points, "
                    f"base {c['base']}, {c['epochs']} epochs), loss `{s['loss']}`")
            cmd = (f"pcdist upsample train --config {c['name']} --data {s['data']} --resume {args} --threads 1 "
                   f"--out {name}.pt")
        rows.append(f"| `{name}.pt` | {what} | `{cmd}` | `{s['revision']}` | `{s['data']}` | {size:.2f} MB |")
    text = ["# Pretrained upsamplers (seed 0 of the loss ablation)", "",
            f"Copied from `{work}` by `/usr/bin/python3 scripts/publish_models.py {work}` after "
            "`bash scripts/train_ablation.sh` (which runs each command below, on one thread). Each `NAME.pt.jsonl` is the "
            "model's full training log (its first line: revision, configuration, data, seed). Held out from all "
            "training: KITTI 000006 and 000007 and simulated streets 7 and 8.", "",
            "```sh",
            "build/cli/pcdist decimate scan.bin low.bin                               # a 64-ring scan -> its even rings",
            "build/cli/pcdist upsample run --model results/models/swd.pt low.bin out.bin  # any model here, no training",
            "```", "",
            "| file | model | command | revision | data | size |", "|---|---|---|---|---|---|"] + rows
    with open(os.path.join(out, "README.md"), "w") as f:
        f.write("\n".join(text) + "\n")
    print(f"wrote {out}/README.md and {len(rows)} models")


if __name__ == "__main__":
    main(sys.argv[1:])

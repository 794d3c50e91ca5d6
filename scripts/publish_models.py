#!/usr/bin/python3
"""Copies the seed-0 models into results/models/ and writes results/models/README.md.

    /usr/bin/python3 scripts/publish_models.py [ABLATION_WORK [COMPARISON_WORK]]
    (defaults build/ablation-reference, results/training/comparison; the binary: PCDIST, default build/cli/pcdist)

ABLATION_WORK/<name>-s0.pt (+ .pt.jsonl, the full training log) -> results/models/<name>.pt for cd, emd, swd (the
reference network trained with each loss) and ring (the ring refiner), copied as they are;
COMPARISON_WORK/<name>-duplicate-xyz-s0.pt (each baseline's published input) -> results/models/<name>.pt for the
baselines punet, 3pu, pugan and COMPARISON_WORK/fcae-<loss>-s0.pt -> results/models/autoencoder/fcae-<loss>.pt for PointNetFCAE, through `pcdist upsample export` (no optimiser state).
The README names, per model, the command that trained it, the code revision, data, seed, size and the training
log, all read from the log's start line.
"""
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import table_support  # noqa: E402

MODELS = {  # published name -> (which work folder, run in it, the training script's arguments that made it)
    "cd": ("ablation", "cd-s0", "--loss cd --seed 0"),
    "emd": ("ablation", "emd-s0", "--loss emd --seed 0"),
    "swd": ("ablation", "swd-s0", "--loss swd --seed 0"),
    "ring": ("ablation", "ring-s0", "--model ring --seed 0"),
    "punet": ("comparison", "punet-duplicate-xyz-s0", "--model punet --base duplicate --sensor-features false --seed 0"),
    "3pu": ("comparison", "3pu-duplicate-xyz-s0", "--model 3pu --base duplicate --sensor-features false --seed 0"),
    "pugan": ("comparison", "pugan-duplicate-xyz-s0", "--model pugan --base duplicate --sensor-features false --seed 0"),
    "autoencoder/fcae-cd": ("comparison", "fcae-cd-s0", "--model fcae --loss cd --seed 0"),
    "autoencoder/fcae-emd": ("comparison", "fcae-emd-s0", "--model fcae --loss emd --seed 0"),
    "autoencoder/fcae-swd": ("comparison", "fcae-swd-s0", "--model fcae --loss swd --seed 0"),
}


def start_line(log):
    with open(log) as f:
        for line in f:
            j = json.loads(line)
            if j.get("event") == "start":
                return j
    raise SystemExit(f"publish_models: {log} has no start line")


def main(argv):
    works = {"ablation": argv[0] if argv else "build/ablation-reference",
             "comparison": argv[1] if len(argv) > 1 else "results/training/comparison"}
    scripts = {"ablation": "scripts/train_ablation.sh", "comparison": "scripts/train_comparison.sh"}
    pcdist = os.environ.get("PCDIST", "build/cli/pcdist")
    out = "results/models"
    os.makedirs(os.path.join(out, "autoencoder"), exist_ok=True)
    rows = []
    for name, (which, run, args) in MODELS.items():
        src = os.path.join(works[which], run + ".pt")
        if not os.path.exists(src):
            raise SystemExit(f"publish_models: {src} not found (train it: bash {scripts[which]})")
        dst = os.path.join(out, name + ".pt")
        if which == "comparison":
            subprocess.run([pcdist, "upsample", "export", "--model", src, "--out", dst], check=True, capture_output=True)
        else:
            shutil.copyfile(src, dst)
        shutil.copyfile(src + ".jsonl", dst + ".jsonl")
        s = start_line(src + ".jsonl")
        size = os.path.getsize(dst) / 1e6
        if name == "ring":
            what = f"ring refiner (hidden {s['options']['hidden']}, {s['options']['epochs']} epochs)"
            cmd = f"pcdist upsample train --model ring --data {s['data']} --seed {s['seed']} --threads 1 --out {name}.pt"
        else:
            c = s["config"]
            arch = {"points": "reference network", "punet": "PU-Net", "3pu": "3PU (one 2x unit)", "pugan": "PU-GAN (generator and discriminator)",
                    "fcae": "PointNetFCAE autoencoder"}[c.get("model", "points")]
            done, _, _ = table_support.training_progress(src + ".jsonl")
            epochs = f"{c['epochs']} epochs" if done >= c["epochs"] else f"stopped after {done} of {c['epochs']} epochs"
            what = (f"{arch}, config `{c['name']}` ({c['patch_points']} -> {2 * c['patch_points']} points, "
                    f"base {c['base']}, {epochs}), loss `{s['loss']}`")
            cmd = (f"pcdist upsample train --config {c['name']} --data {s['data']} --resume {args} --threads 1 "
                   f"--out {name}.pt")
        rows.append(f"| `{name}.pt` | {what} | `{cmd}` | `{s['revision']}` | `{s['data']}` | {size:.2f} MB |")
    text = ["# Pretrained models (seed 0 of the loss ablation and of the comparison)", "",
            f"Copied from `{works['ablation']}` and `{works['comparison']}` by `/usr/bin/python3 scripts/publish_models.py "
            f"{works['ablation']} {works['comparison']}` after `bash scripts/train_ablation.sh` and "
            "`bash scripts/train_comparison.sh` (which run each command below, on one thread; the comparison's models "
            "through `pcdist upsample export`, without their optimiser state). Each `NAME.pt.jsonl` is the "
            "model's full training log (its first line: revision, configuration, data, seed). Held out from all "
            "training: KITTI 000006 and 000007 and simulated streets 7 and 8.", "",
            "```sh",
            "build/cli/pcdist decimate scan.bin low.bin                               # a 64-ring scan -> its even rings",
            "build/cli/pcdist upsample run --model results/models/swd.pt low.bin out.bin  # any upsampler here, no training",
            "```", "",
            "| file | model | command | revision | data | size |", "|---|---|---|---|---|---|"] + rows
    with open(os.path.join(out, "README.md"), "w") as f:
        f.write("\n".join(text) + "\n")
    print(f"wrote {out}/README.md and {len(rows)} models")


if __name__ == "__main__":
    main(sys.argv[1:])

"""What scoring a data set costs: `pcdist evaluate` at its defaults on held-out KITTI scans (decimated to their
even rings, upsampled by `interp`), timed with /usr/bin/time -v at 1 and 2 threads and as 2 single-thread
shards under GNU parallel (scripts/parallel_evaluate.sh); from the per-scan cost, what the KITTI val set
(3769 scans) costs on N nodes. Writes results/evaluate_cost.{md,json}.
    /usr/bin/python3 scripts/evaluate_cost.py --kitti ../shared/data/kitti [--scans 000006,000007]"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(__file__))
import table_support  # noqa: E402

KITTI_VAL_SCANS = 3769


def timed(command, env_threads):
    """(wall seconds, peak resident MB) of a command under /usr/bin/time -v."""
    env = dict(os.environ, OMP_NUM_THREADS=str(env_threads), OMP_WAIT_POLICY="passive")
    run = subprocess.run(["/usr/bin/time", "-v"] + command, capture_output=True, text=True, env=env)
    if run.returncode != 0:
        sys.exit(f"evaluate_cost.py: {' '.join(command)} failed:\n{run.stderr}")
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)", run.stderr)
    h, m, s = wall.groups()
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", run.stderr).group(1))
    return (int(h or 0) * 3600 + int(m) * 60 + float(s)), rss / 1024


def prepare(work, sources, pcdist):
    """work/{gt,low,pred}/NAME.bin for every (name, make_ground_truth) source: decimated, upsampled by interp."""
    shutil.rmtree(work, ignore_errors=True)
    for sub in ("gt", "low", "pred"):
        os.makedirs(os.path.join(work, sub))
    for name, make in sources:
        gt, low, pred = (os.path.join(work, d, name + ".bin") for d in ("gt", "low", "pred"))
        make(gt)
        subprocess.run([pcdist, "decimate", gt, low], check=True, capture_output=True)
        subprocess.run([pcdist, "upsample", "baseline", "--method", "interp", low, pred], check=True, capture_output=True)
    return ["--pred-dir", os.path.join(work, "pred"), "--gt-dir", os.path.join(work, "gt"), "--low-dir", os.path.join(work, "low")]


def measure(label, work, data, scans, pcdist):
    """The three runs of one data set: 1 thread, 2 threads, 2 single-thread shards under GNU parallel."""
    runs = []
    for threads in (1, 2):
        wall, rss = timed([pcdist, "evaluate"] + data + ["--format", "json", "--out", os.path.join(work, f"t{threads}.json")],
                          threads)
        runs.append({"data": label, "how": f"one process, {threads} thread{'s' if threads > 1 else ''}", "wall_s": wall,
                     "peak_rss_mb": rss, "per_scan_s": wall / scans})
    wall, rss = timed(["bash", "scripts/parallel_evaluate.sh", "--shards", "2", "--jobs", "2", "--pcdist", pcdist,
                       "--out", os.path.join(work, "sharded.json"), "--"] + data + ["--threads", "1"], 1)
    runs.append({"data": label, "how": "2 shards x 1 thread (parallel_evaluate.sh)", "wall_s": wall, "peak_rss_mb": rss,
                 "per_scan_s": wall / scans})
    report = json.load(open(os.path.join(work, "t1.json")))
    points = [s["points_in_files"]["truth"] for s in report["scans"]]
    return runs, points, table_support.emd_scope_of(report)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pcdist", default="build/cli/pcdist")
    ap.add_argument("--kitti", default="../shared/data/kitti")
    ap.add_argument("--scans", default="000006,000007", help="held-out KITTI scans (not used in any training)")
    ap.add_argument("--simulated", default="21,22,23,24", help="seeds of simulated full HDL-64E scans (not trained on)")
    ap.add_argument("--work", default="build/evaluate-cost")
    ap.add_argument("--out", default="results/evaluate_cost")
    args = ap.parse_args()
    names = args.scans.split(",")
    for n in names:
        if not os.path.exists(os.path.join(args.kitti, n + ".bin")):
            sys.exit(f"evaluate_cost.py: {os.path.join(args.kitti, n + '.bin')}: no such scan (--kitti)")
    seeds = args.simulated.split(",")
    kitti_work, sim_work = os.path.join(args.work, "kitti"), os.path.join(args.work, "simulated")
    kitti = prepare(kitti_work, [(n, lambda gt, n=n: shutil.copy(os.path.join(args.kitti, n + ".bin"), gt)) for n in names],
                    args.pcdist)
    sim = prepare(sim_work, [(f"sim{s}", lambda gt, s=s: subprocess.run([args.pcdist, "simulate", "--seed", s, "--out", gt],
                                                                          check=True, capture_output=True)) for s in seeds],
                  args.pcdist)
    kitti_label = f"KITTI {', '.join(names)} (front-camera crops)"
    sim_label = f"simulated full HDL-64E scans, seeds {', '.join(seeds)}"
    runs_k, points_k, emd_scope = measure(kitti_label, kitti_work, kitti, len(names), args.pcdist)
    runs_s, points_s, _ = measure(sim_label, sim_work, sim, len(seeds), args.pcdist)
    runs = runs_k + runs_s

    core_s = runs_s[0]["per_scan_s"]  # full scans, one thread: the cost of a scan on one core
    nodes = [{"nodes": n, "cores_per_node": c, "minutes": KITTI_VAL_SCANS * core_s / (n * c) / 60}
             for n, c in ((1, 2), (1, 16), (4, 16), (16, 16))]
    rev = table_support.revision()
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out + ".json", "w") as f:
        json.dump({"kitti": {"scans": names, "truth_points": points_k}, "simulated": {"seeds": seeds, "truth_points": points_s},
                   "runs": runs, "kitti_val_scans": KITTI_VAL_SCANS, "core_seconds_per_full_scan": core_s,
                   "val_set_estimate": nodes, "provenance": table_support.provenance(args.pcdist)}, f, indent=2)
    with open(args.out + ".md", "w") as f:
        f.write(f"Made by `/usr/bin/python3 scripts/evaluate_cost.py` at revision `{rev}`: `pcdist evaluate` at its "
                f"defaults (whole scans, {emd_scope}, 100 SWD directions, 2000 bootstrap resamples) on "
                f"held-out KITTI {', '.join(names)} ({', '.join(map(str, points_k))} points: the samples are front-camera "
                f"crops) and on simulated full HDL-64E scans ({', '.join(map(str, points_s))} points), each decimated to "
                f"its even rings and upsampled by `interp`; wall time and peak memory from `/usr/bin/time -v` on this "
                f"2-core machine (shared: timings are indicative).\n\n")
        f.write("| data | run | wall (s) | per scan (s) | peak memory (MB, largest process) |\n|---|---|---|---|---|\n")
        for r in runs:
            f.write(f"| {r['data']} | {r['how']} | {r['wall_s']:.1f} | {r['per_scan_s']:.2f} | {r['peak_rss_mb']:.0f} |\n")
        f.write(f"\nThe KITTI val set ({KITTI_VAL_SCANS} full scans) at {core_s:.2f} core-seconds per full scan (the "
                f"1-thread run on the simulated full scans), one single-thread shard per core "
                f"(`scripts/parallel_evaluate.sh --shards N`, or `sbatch --array=1-N scripts/slurm/evaluate.sbatch`), "
                f"assuming shards scale linearly (each is independent):\n\n")
        f.write("| nodes x cores | minutes |\n|---|---|\n")
        for n in nodes:
            f.write(f"| {n['nodes']} x {n['cores_per_node']} | {n['minutes']:.1f} |\n")
    print(f"evaluate_cost.py: wrote {args.out}.md, {args.out}.json")


if __name__ == "__main__":
    main()

"""Shared by the scripts that write results tables: the revision a table names, provenance, JSON lookups."""
import json
import math
import os
import subprocess
import sys


def revision():
    """The revision of the code a table comes from: `git describe --always`, with "-dirty" when the code
    differs from it (uncommitted changes anywhere but results/ and plots/, which the commands rewrite as
    they run), or "unknown" outside a git checkout."""
    try:
        described = subprocess.run(["git", "describe", "--always"], capture_output=True, text=True,
                                   check=True).stdout.strip()
        changes = subprocess.run(["git", "status", "--porcelain", "--", ".", ":(exclude)results", ":(exclude)plots"],
                                 capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return described + ("-dirty" if changes else "")


def provenance(pcdist="build/cli/pcdist", seed=None):
    """The `provenance` object of a results JSON written by a script: the build of the pcdist binary that
    made the numbers (`pcdist version --json`: revision, compiler, build_type, march, cxx_flags, threads),
    with this working tree's revision, this script's command line and its seed."""
    out = {}
    try:
        out = json.loads(subprocess.run([pcdist, "version", "--json"], capture_output=True, text=True,
                                        check=True).stdout)
    except (OSError, subprocess.CalledProcessError, ValueError):
        out = {"binary": "unavailable: " + pcdist}
    out["binary_revision"] = out.get("revision")
    out["revision"] = revision()
    out["seed"] = seed
    out["command"] = [os.path.relpath(sys.argv[0])] + sys.argv[1:]
    return out


def metric_names(pcdist="build/cli/pcdist", every=False):
    """The metric names in report order as the binary lists them (`pcdist metrics --format json`): those
    "all" means, or every one with every=True. Exits with the reason when the binary cannot say."""
    try:
        specs = json.loads(subprocess.run([pcdist, "metrics", "--format", "json"], capture_output=True, text=True,
                                          check=True).stdout)
    except (OSError, subprocess.CalledProcessError, ValueError) as e:
        sys.exit(f"{os.path.basename(sys.argv[0])}: cannot list the metrics with `{pcdist} metrics --format json`: {e}")
    return [s["name"] for s in specs if every or s["in_all"]]


def training_progress(log):
    """(last finished epoch, planned epochs, stopped) of a `pcdist upsample train` log (.jsonl): the largest "epoch"
    of its lines, the epochs its last start or resume line plans (a patch network's under "config", the ring
    refiner's under "options"), and whether a stop line follows that line (the ring refiner stops early by
    --patience)."""
    done, planned, stopped = 0, None, False
    with open(log) as f:
        for line in f:
            if line.strip():
                row = json.loads(line)
                if row.get("event") in ("start", "resume"):
                    planned = (row.get("config") or row.get("options") or {}).get("epochs")
                    stopped = False
                elif row.get("event") == "stop":
                    stopped = True
                done = max(done, row.get("epoch", 0))
    if planned is None:
        raise ValueError(f"{log}: no start line naming its epochs (not a training log)")
    return done, planned, stopped


def finished(log):
    """Whether a training log's run is over: stopped, or at its planned epochs."""
    done, planned, stopped = training_progress(log)
    return stopped or done >= planned


def training_state(log):
    """What a training log's run needs next: "finished"; "running" (a patch network: its checkpoint resumes); or
    "restarts" (an unfinished ring refiner: `--resume` does not continue it, it trains again from the start)."""
    if finished(log):
        return "finished"
    with open(log) as f:
        first = json.loads(f.readline())
    return "restarts" if first.get("model") == "ring_refiner" else "running"


def finished_training_log(path, script):
    """(start line, stop line or None, last epoch line with validation scores or None) of a finished
    `pcdist upsample train` log. Exits naming `script` and the log when it is missing or has not finished."""
    if not os.path.exists(path):
        sys.exit(f"{script}: {path} not found (bash scripts/train_studies.sh)")
    if not finished(path):
        sys.exit(f"{script}: {path} has not reached its planned epochs (unfinished)")
    with open(path) as f:
        rows = [json.loads(line) for line in f if line.strip()]
    start = next(r for r in rows if r.get("event") == "start")
    stop = next((r for r in reversed(rows) if r.get("event") == "stop"), None)
    last = max((r for r in rows if "epoch" in r and "val" in r), key=lambda r: r["epoch"], default=None)
    return start, stop, last


def one_revision(starts, script):
    """The code revision that every start line names; exits naming `script` when they name several."""
    revisions = sorted({s["revision"] for s in starts})
    if len(revisions) != 1:
        sys.exit(f"{script}: the models come from several code revisions ({', '.join(revisions)})")
    return revisions[0]


def read_json(path):
    with open(path) as f:
        return json.load(f)


def interval_text(cell, digits=4, signed=False):
    """A cell {"mean", "ci95"} as "mean [low, high]" ("-" for none or a non-finite mean); signed: with + on positives."""
    if cell is None or not math.isfinite(cell["mean"]):
        return "-"
    f = f"{{:{'+' if signed else ''}.{digits}f}}"
    return f"{f.format(cell['mean'])} [{f.format(cell['ci95'][0])}, {f.format(cell['ci95'][1])}]"


def get(tree, path):
    """tree[path[0]][path[1]]..., or None where a key is missing or a value is null."""
    for key in path:
        if not isinstance(tree, dict) or tree.get(key) is None:
            return None
        tree = tree[key]
    return tree


def emd_scope(emd_points):
    """How an evaluation scored EMD, from its `emd_points` setting (0: full size)."""
    return ("EMD at full size (n = the smaller side)" if int(emd_points) == 0
            else f"EMD on equal-size subsamples of at most {int(emd_points)} points")


def emd_scope_of(report):
    """emd_scope of a `pcdist evaluate` data-set report, from what its scans scored: full size when every
    scan's EMD ran on its smaller side, else the largest n (the cap)."""
    scans = report["scans"]
    if all(s["emd_points"] == min(s["points"]["prediction"], s["points"]["truth"]) for s in scans):
        return emd_scope(0)
    return emd_scope(max(s["emd_points"] for s in scans))


if __name__ == "__main__":
    # `table_support.py finished LOG`: exit 0 when the training log's run is over, 1 when not yet;
    # `table_support.py state LOG`: print training_state (finished, running or restarts)
    if len(sys.argv) != 3 or sys.argv[1] not in ("finished", "state"):
        sys.exit("usage: table_support.py finished|state LOG.pt.jsonl")
    if sys.argv[1] == "state":
        print(training_state(sys.argv[2]))
        sys.exit(0)
    sys.exit(0 if finished(sys.argv[2]) else 1)

#!/usr/bin/python3
"""Instruction-count regression gate for the metrics (see bench/gate/README.md).

Wall time on shared CI machines is too noisy to gate on; instruction counts under valgrind are
repeatable for the same binary and inputs. For every probe of pcdist_gate_probe (a metric, or its
gradient, on fixed clouds, one thread) this counts the instructions of the metric call with callgrind
and compares them with the committed baseline results/bench/instruction_baseline.json.

    bench/gate/gate.py                         # check: table, exit 1 on a regression > tolerance
    bench/gate/gate.py --update                # re-measure (twice, must agree) and rewrite the baseline
    bench/gate/gate.py --only cd,swd           # a subset
    bench/gate/gate.py --probe-args "--repeat-work 2"   # injected 2x slowdown: must fail (tests)

Exit codes: 0 pass, 1 regression (or a probe missing from the baseline), 2 usage/setup error.
"""
import argparse
import concurrent.futures
import datetime
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_PROBE = os.path.join(ROOT, os.environ.get("PCDIST_BUILD_DIR", "build"), "bench", "gate", "pcdist_gate_probe")
DEFAULT_BASELINE = os.path.join(ROOT, "results", "bench", "instruction_baseline.json")
DEFAULT_TOLERANCE = 0.01


class SetupError(Exception):
    pass


def count_instructions(probe, name, extra):
    """Instructions executed inside the probe's counted region (callgrind Ir total)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive", OMP_DYNAMIC="false")
        cmd = ["valgrind", "--tool=callgrind", "--collect-atstart=no", f"--callgrind-out-file={out}",
               probe, "--metric", name, *extra]
        run = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=tmp)
        if run.returncode != 0:
            raise SetupError(f"{' '.join(cmd)} failed ({run.returncode}):\n{run.stderr[-2000:]}")
        with open(out) as f:
            text = f.read()
        m = re.search(r"^(?:totals|summary):\s+(\d+)", text, re.M)
        if not m:
            raise SetupError(f"no instruction total in the callgrind output of {name}")
        return int(m.group(1))


def measure(probe, names, extra, jobs):
    """{name: count}, probes run `jobs` at a time (counts do not depend on machine load)."""
    counts = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(count_instructions, probe, n, extra): n for n in names}
        for fut in concurrent.futures.as_completed(futures):
            name = futures[fut]
            counts[name] = fut.result()
            print(f"gate: {name:<18} {counts[name]:>15,d} instructions", file=sys.stderr, flush=True)
    return {n: counts[n] for n in names}


def probe_names(probe):
    run = subprocess.run([probe, "--list"], capture_output=True, text=True, check=True)
    return run.stdout.split()


def git_revision():
    run = subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty", "--abbrev=12"],
                         capture_output=True, text=True)
    return run.stdout.strip() or "unknown"


def valgrind_version():
    run = subprocess.run(["valgrind", "--version"], capture_output=True, text=True)
    return run.stdout.strip() if run.returncode == 0 else None


def main():
    ap = argparse.ArgumentParser(description="Instruction-count regression gate (callgrind).")
    ap.add_argument("--probe", default=DEFAULT_PROBE, help="pcdist_gate_probe binary (default: build/bench/gate/)")
    ap.add_argument("--baseline", default=DEFAULT_BASELINE)
    ap.add_argument("--tolerance", type=float, default=None,
                    help=f"allowed relative increase (default: the baseline's, else {DEFAULT_TOLERANCE})")
    ap.add_argument("--only", default="", help="comma-separated probe names")
    ap.add_argument("--update", action="store_true",
                    help="measure twice, require identical counts, write them as the new baseline")
    ap.add_argument("--probe-args", default="", help="extra probe arguments (tests: --repeat-work 2)")
    ap.add_argument("--jobs", type=int, default=2, help="valgrind runs in parallel (default 2)")
    args = ap.parse_args()

    start = time.monotonic()
    args.probe = os.path.abspath(args.probe)
    if not os.access(args.probe, os.X_OK):
        print(f"gate: probe '{args.probe}' not found: build first (bash scripts/build.sh)", file=sys.stderr)
        return 2
    vg = valgrind_version()
    if vg is None:
        print("gate: valgrind is not installed (bash scripts/setup.sh installs it)", file=sys.stderr)
        return 2
    if args.tolerance is not None and args.tolerance < 0:
        print("gate: --tolerance must be >= 0", file=sys.stderr)
        return 2
    names = probe_names(args.probe)
    if args.only:
        wanted = [w for w in args.only.split(",") if w]
        unknown = sorted(set(wanted) - set(names))
        if unknown:
            print(f"gate: --only: unknown probe(s) {', '.join(unknown)} (known: {', '.join(names)})", file=sys.stderr)
            return 2
        names = wanted
    extra = args.probe_args.split()
    if args.update and extra:
        print("gate: --update with --probe-args would bake the probe arguments into the baseline", file=sys.stderr)
        return 2

    try:
        counts = measure(args.probe, names, extra, args.jobs)
        if args.update:
            again = measure(args.probe, names, extra, args.jobs)
            differ = {n: (counts[n], again[n]) for n in names if counts[n] != again[n]}
            if differ:
                print(f"gate: counts are not repeatable, baseline not written: {differ}", file=sys.stderr)
                return 2
    except SetupError as e:
        print(f"gate: {e}", file=sys.stderr)
        return 2

    if args.update:
        tolerance = DEFAULT_TOLERANCE if args.tolerance is None else args.tolerance
        old = {}
        if os.path.exists(args.baseline):
            with open(args.baseline) as f:
                old = json.load(f).get("counts", {})
        if args.only:  # a subset updates only those probes
            counts = {**old, **counts}
        baseline = {
            "made_by": "bash scripts/gate.sh --update  (bench/gate/gate.py --update)",
            "git_revision": git_revision(),
            "date": datetime.date.today().isoformat(),
            "valgrind": vg,
            "machine": platform.machine(),
            "note": "Instructions (callgrind Ir) of one metric call on the fixed inputs of bench/gate/probe.cpp, "
                    "one thread; measured twice, identical. Regenerate whenever metric code changes on purpose.",
            "tolerance": tolerance,
            "counts": dict(sorted(counts.items())),
        }
        os.makedirs(os.path.dirname(args.baseline), exist_ok=True)
        with open(args.baseline, "w") as f:
            json.dump(baseline, f, indent=1)
            f.write("\n")
        print(f"gate: baseline written to {os.path.relpath(args.baseline, ROOT)} "
              f"({len(counts)} probes, {time.monotonic() - start:.0f} s)")
        return 0

    try:
        with open(args.baseline) as f:
            base_doc = json.load(f)
        base = base_doc["counts"]
    except (OSError, ValueError, KeyError) as e:
        print(f"gate: cannot read baseline '{args.baseline}': {e}", file=sys.stderr)
        return 2
    tolerance = args.tolerance if args.tolerance is not None else base_doc.get("tolerance", DEFAULT_TOLERANCE)

    failed = False
    faster = []
    print(f"{'metric':<18} {'baseline':>15} {'now':>15} {'change':>9}")
    for name in names:
        now = counts[name]
        if name not in base:
            print(f"{name:<18} {'-':>15} {now:>15,d} {'new':>9}  FAIL: not in the baseline (run scripts/gate.sh --update)")
            failed = True
            continue
        change = (now - base[name]) / base[name]
        verdict = ""
        if change > tolerance:
            verdict = f"  FAIL: more than {tolerance:.1%} more instructions"
            failed = True
        elif change < -tolerance:
            verdict = "  faster"
            faster.append(name)
        print(f"{name:<18} {base[name]:>15,d} {now:>15,d} {change:>+8.2%}{verdict}")
    elapsed = time.monotonic() - start
    if faster and not failed:
        print(f"gate: {', '.join(faster)} got faster than the baseline: "
              "lock the gain in with scripts/gate.sh --update", file=sys.stderr)
    if failed:
        print(f"gate: FAILED (tolerance {tolerance:.1%}, {elapsed:.0f} s). If the slowdown is intended, "
              "update the baseline on purpose: scripts/gate.sh --update")
    else:
        print(f"gate: passed (tolerance {tolerance:.1%}, {len(names)} probes, {elapsed:.0f} s)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

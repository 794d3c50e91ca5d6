#!/usr/bin/python3
"""Instruction-count regression gate for the metrics.

Wall time on shared CI machines is too noisy to gate on; instruction counts under valgrind are
repeatable for the same binary and inputs. For every probe of pcdist_gate_probe (a metric, or its
gradient, on fixed 1024-point clouds, one thread), this counts the instructions of the metric call with
callgrind and compares them with the committed baseline.

    bench/gate/gate.py                         # check: table, exit 1 on a regression > tolerance
    bench/gate/gate.py --update                # re-measure and rewrite the baseline (on purpose)
    bench/gate/gate.py --only cd,swd           # a subset

Exit codes: 0 pass, 1 regression (or a probe missing from the baseline), 2 usage/setup error.
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_PROBE = os.path.join(ROOT, "build", "bench", "gate", "pcdist_gate_probe")
DEFAULT_BASELINE = os.path.join(ROOT, "results", "bench", "instruction_baseline.json")


def count_instructions(probe, name, extra):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
        cmd = ["valgrind", "--tool=callgrind", "--collect-atstart=no", f"--callgrind-out-file={out}",
               probe, "--metric", name, *extra]
        run = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"gate: {' '.join(cmd)} failed ({run.returncode}):\n{run.stderr[-2000:]}")
        with open(out) as f:
            text = f.read()
        m = re.search(r"^(?:totals|summary):\s+(\d+)", text, re.M)
        if not m:
            sys.exit(f"gate: no instruction total in {out}")
        return int(m.group(1))


def probe_names(probe):
    run = subprocess.run([probe, "--list"], capture_output=True, text=True, check=True)
    return run.stdout.split()


def main():
    ap = argparse.ArgumentParser(description="Instruction-count regression gate (callgrind).")
    ap.add_argument("--probe", default=DEFAULT_PROBE)
    ap.add_argument("--baseline", default=DEFAULT_BASELINE)
    ap.add_argument("--tolerance", type=float, default=0.02, help="allowed relative increase (default 0.02 = 2%%)")
    ap.add_argument("--only", default="", help="comma-separated probe names")
    ap.add_argument("--update", action="store_true", help="write the measured counts as the new baseline")
    ap.add_argument("--probe-args", default="", help="extra probe arguments (tests: --repeat-work 2)")
    args = ap.parse_args()

    if not os.access(args.probe, os.X_OK):
        print(f"gate: probe '{args.probe}' not found: build first (bash scripts/build.sh)", file=sys.stderr)
        return 2
    if subprocess.run(["valgrind", "--version"], capture_output=True).returncode != 0:
        print("gate: valgrind is not installed (bash scripts/setup.sh installs it)", file=sys.stderr)
        return 2
    names = probe_names(args.probe)
    if args.only:
        wanted = args.only.split(",")
        unknown = sorted(set(wanted) - set(names))
        if unknown:
            print(f"gate: --only: unknown probe(s) {', '.join(unknown)} (known: {', '.join(names)})", file=sys.stderr)
            return 2
        names = wanted
    extra = args.probe_args.split()

    counts = {}
    for name in names:
        counts[name] = count_instructions(args.probe, name, extra)
        print(f"gate: {name:<18} {counts[name]:>14,d} instructions", file=sys.stderr, flush=True)

    if args.update:
        baseline = {"made_by": "bench/gate/gate.py --update", "machine": platform.machine(),
                    "tolerance": args.tolerance, "counts": counts}
        os.makedirs(os.path.dirname(args.baseline), exist_ok=True)
        with open(args.baseline, "w") as f:
            json.dump(baseline, f, indent=1, sort_keys=True)
            f.write("\n")
        print(f"gate: baseline written to {os.path.relpath(args.baseline, ROOT)}")
        return 0

    try:
        with open(args.baseline) as f:
            base = json.load(f)["counts"]
    except (OSError, ValueError, KeyError) as e:
        print(f"gate: cannot read baseline '{args.baseline}': {e}", file=sys.stderr)
        return 2

    failed = False
    print(f"{'metric':<18} {'baseline':>14} {'now':>14} {'change':>9}")
    for name in names:
        now = counts[name]
        if name not in base:
            print(f"{name:<18} {'-':>14} {now:>14,d} {'new':>9}  FAIL: not in the baseline (run --update)")
            failed = True
            continue
        change = (now - base[name]) / base[name]
        verdict = ""
        if change > args.tolerance:
            verdict = f"  FAIL: more than {args.tolerance:.0%} slower"
            failed = True
        print(f"{name:<18} {base[name]:>14,d} {now:>14,d} {change:>+8.2%}{verdict}")
    print("gate: FAILED" if failed else f"gate: passed (tolerance {args.tolerance:.0%})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

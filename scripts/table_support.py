"""Shared by the scripts that write results tables: the revision a table names, provenance, JSON lookups."""
import json
import os
import subprocess
import sys


def revision():
    """`git describe --always --dirty` of the working tree ("-dirty" when it has changes), or "unknown"."""
    try:
        return subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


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


def get(tree, path):
    """tree[path[0]][path[1]]..., or None where a key is missing or a value is null."""
    for key in path:
        if not isinstance(tree, dict) or tree.get(key) is None:
            return None
        tree = tree[key]
    return tree

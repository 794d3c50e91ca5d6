"""Shared by the scripts that write results tables: the revision a table names, and JSON lookups."""
import subprocess


def revision():
    """`git describe --always --dirty` of the working tree ("-dirty" when it has changes), or "unknown"."""
    try:
        return subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def get(tree, path):
    """tree[path[0]][path[1]]..., or None where a key is missing or a value is null."""
    for key in path:
        if not isinstance(tree, dict) or tree.get(key) is None:
            return None
        tree = tree[key]
    return tree

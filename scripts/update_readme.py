#!/usr/bin/python3
"""Copies generated results into README.md, bench/README.md and the pages of docs/, so no number in them is
typed by hand.

Every block
    <!-- BEGIN include results/some/table.md -->
    ...
    <!-- END include -->
is replaced by the current content of that file. Run after the commands that write results/:
    /usr/bin/python3 scripts/update_readme.py
A missing file is an error (exit 2), naming it, and README.md is left as it was.
--root DIR works on DIR/README.md with paths relative to DIR (for tests; default: this repository).
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BLOCK = re.compile(r"(<!-- BEGIN include (\S+) -->\n)(.*?)(<!-- END include -->)", re.S)


def main(argv):
    root = ROOT
    if len(argv) == 2 and argv[0] == "--root":
        root = argv[1]
    elif argv:
        print("usage: update_readme.py [--root DIR]", file=sys.stderr)
        return 2
    status = 0
    docs = os.path.join(root, "docs")
    pages = sorted(os.path.join("docs", f) for f in os.listdir(docs) if f.endswith(".md")) if os.path.isdir(docs) else []
    for name in ["README.md", os.path.join("bench", "README.md")] + pages:
        readme = os.path.join(root, name)
        if os.path.exists(readme) or name == "README.md":
            status = max(status, update(root, name))
    return status


def update(root, name):
    """Fills the include blocks of root/name; 2 (and the file unchanged) when an included file is missing."""
    readme = os.path.join(root, name)
    text = open(readme).read()
    missing = []

    def fill(m):
        path = os.path.join(root, m.group(2))
        if not os.path.exists(path):
            missing.append(m.group(2))
            return m.group(0)
        body = open(path).read()
        return m.group(1) + body + ("" if body.endswith("\n") else "\n") + m.group(4)

    new = BLOCK.sub(fill, text)
    if missing:
        print(f"update_readme: missing {', '.join(missing)} (in {name}): run the command that writes it", file=sys.stderr)
        return 2
    if new != text:
        open(readme, "w").write(new)
        print(f"update_readme: {name} updated")
    return 0

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env bash
# Builds the pcdist binary of one code revision, for trainings that must all come from it (--resume refuses a
# binary of another revision than the run's log records): a clean worktree of REV in build/train-REV/src, built
# into build/train-REV/build (Release, the CLI: pcdist and the LibTorch half it runs, pcdist-upsample). Prints the binary's path; a second call only prints it.
#   scripts/training_binary.sh REV        e.g. the revision of results/training/*/*.pt.jsonl's start lines
set -euo pipefail
cd "$(dirname "$0")/.."
rev=$(git rev-parse --short=7 "${1:?usage: scripts/training_binary.sh REV}^{commit}")
dir=build/train-$rev
binary=$dir/build/cli/pcdist
if [[ ! -x $binary ]]; then
  [[ -d $dir/src ]] || git worktree add --detach "$dir/src" "$rev" >&2
  options=(-DCMAKE_BUILD_TYPE=Release)
  if command -v ccache >/dev/null; then options+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$dir/src" -B "$dir/build" "${options[@]}" >&2
  cmake --build "$dir/build" -j "$(nproc)" --target pcdist pcdist-upsample >&2
fi
realpath "$binary"

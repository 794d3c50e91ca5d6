#!/usr/bin/env bash
# Commits the training state of scripts/train_studies.sh, so that a fresh machine continues the studies:
#   scripts/commit_training_state.sh [--in-progress] [TRAINING]     (default results/training)
# Every run under TRAINING whose log (NAME.pt.jsonl) is new or changed: a finished one (stopped, or at its
# planned epochs) with its model, log and console output (NAME.pt, NAME.pt.jsonl, NAME.out), in one commit;
# with --in-progress also the patch networks still training (their checkpoint keeps the optimiser state and
# `--resume` continues at its last epoch), in a second commit. A ring refiner restarts rather than resumes, so an
# unfinished one is never committed. The folders' choices (lr_choice.json, runs.txt, .gitignore) and the links
# of final/ into sweep/ go with the first commit. Commits only under TRAINING; prints each commit, or that
# nothing changed.
set -euo pipefail
cd "$(dirname "$0")/.."
in_progress=0
if [[ ${1:-} == --in-progress ]]; then in_progress=1; shift; fi
training=${1:-results/training}
[[ -d $training ]] || { echo "commit_training_state: $training is not a folder" >&2; exit 2; }
# new or changed files under TRAINING, one path per line
mapfile -t changed < <(git status --porcelain --untracked-files=all -- "$training" | cut -c4-)
finished=() running=() extra=()
for path in "${changed[@]}"; do
  if [[ -L $path ]]; then extra+=("$path"); continue; fi
  case $path in
    *.pt.jsonl)
      case $(/usr/bin/python3 scripts/table_support.py state "$path") in
        finished) finished+=("${path%.pt.jsonl}") ;;
        running) running+=("${path%.pt.jsonl}") ;;
      esac ;;
    */lr_choice.json|*/runs.txt|*/.gitignore) extra+=("$path") ;;
  esac
done
commit() {  # commit WHAT RUN... : commits exactly these runs' files (and, for the first commit, the extras)
  local what=$1 run f files=() names=()
  shift
  for run in "$@"; do
    for f in "$run.pt" "$run.pt.jsonl" "$run.out"; do
      if [[ -e $f ]]; then files+=("$f"); fi
    done
    names+=("$(basename "$run")")
  done
  if [[ $what == finished ]]; then files+=("${extra[@]}"); fi
  git add -- "${files[@]}"
  git commit -q -m "Training state: ${names[*]:-the folder choices} ($what)" -- "${files[@]}"
  git log --oneline -1
}
if ((${#finished[@]} + ${#extra[@]})); then commit finished "${finished[@]}"; fi
if ((in_progress && ${#running[@]})); then commit "in progress" "${running[@]}"; fi
if ((${#finished[@]} + ${#extra[@]} == 0)) && ! ((in_progress && ${#running[@]})); then
  echo "commit_training_state: nothing to commit in $training"
fi

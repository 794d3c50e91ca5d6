#!/usr/bin/env bash
# A data set evaluated in N shards under GNU parallel (Debian `parallel`), on this machine or on many
# hosts that share the folders, then merged into exactly the unsharded result.
#   bash scripts/parallel_evaluate.sh --shards N --out RESULT.json [--csv RESULT.csv] [--jobs J] [--sshloginfile HOSTS] \
#        [--pcdist BIN] -- --pred-dir P --gt-dir G [other pcdist evaluate options]
# Writes RESULT.json.shards/shard_I.json (one per shard) and RESULT.json (pcdist merge: the data-set JSON
# of the unsharded pcdist evaluate; `pcdist merge ... --format table` prints its table), and with --csv the
# per-scan CSV of `pcdist evaluate --csv`. J jobs at a time (default: the cores of this machine), each with
# max(1, cores / J) threads (pcdist evaluate --threads and OMP_NUM_THREADS), unless the options after --
# hold --threads (with --sshloginfile the cores are this machine's: give --threads for other hosts).
# Resumable: rerunning the same command skips finished shards (parallel --joblog/--resume) and, inside an
# unfinished shard, its finished scans (pcdist evaluate journals them in shard_I.json.partial).
set -euo pipefail

usage() { echo "usage: parallel_evaluate.sh --shards N --out RESULT.json [--csv RESULT.csv] [--jobs J] [--sshloginfile HOSTS] [--pcdist BIN] -- EVALUATE-OPTIONS..." >&2; exit 2; }
cores=$(nproc)
shards="" out="" csv="" jobs=$cores hosts="" pcdist=""
while (($#)); do
  case $1 in
    --shards) shards=${2:-}; shift 2 ;;
    --out) out=${2:-}; shift 2 ;;
    --csv) csv=${2:-}; shift 2 ;;
    --jobs) jobs=${2:-}; shift 2 ;;
    --sshloginfile) hosts=${2:-}; shift 2 ;;
    --pcdist) pcdist=${2:-}; shift 2 ;;
    --) shift; break ;;
    *) echo "parallel_evaluate.sh: unknown option $1" >&2; usage ;;
  esac
done
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "parallel_evaluate.sh: --shards must be a count >= 1, got '$shards'" >&2; usage; }
[[ -n $out ]] || { echo "parallel_evaluate.sh: --out RESULT.json is required" >&2; usage; }
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "parallel_evaluate.sh: --jobs must be a count >= 1, got '$jobs'" >&2; usage; }
(($#)) || { echo "parallel_evaluate.sh: no pcdist evaluate options after --" >&2; usage; }
command -v parallel >/dev/null || { echo "parallel_evaluate.sh: GNU parallel not found (apt-get install parallel)" >&2; exit 2; }
if [[ -z $pcdist ]]; then
  pcdist=$(cd "$(dirname "$0")/.." && pwd)/build/cli/pcdist
fi
[[ -x $pcdist ]] || { echo "parallel_evaluate.sh: $pcdist is not an executable (build first, or --pcdist BIN)" >&2; exit 2; }

# each job's share of the cores, unless the evaluate options set the threads
threads=()
user_threads=0
for arg in "$@"; do [[ $arg == --threads || $arg == --threads=* ]] && user_threads=1; done
if ((!user_threads)); then
  per_job=$((cores / jobs))
  ((per_job >= 1)) || per_job=1
  threads=(env "OMP_NUM_THREADS=$per_job")
  set -- "$@" --threads "$per_job"
fi

dir="$out.shards"
mkdir -p "$dir"
remote=()
[[ -n $hosts ]] && remote=(--sshloginfile "$hosts" --workdir "$PWD")
# one job per shard; {} is the shard index I; --halt: stop at the first failing shard
parallel --will-cite --jobs "$jobs" "${remote[@]}" --joblog "$dir/joblog" --resume --halt now,fail=1 \
  "${threads[@]}" "$pcdist" evaluate "$@" --shard {}/"$shards" --out "$dir/shard_{}.json" ::: $(seq 1 "$shards")
shard_files=()
for i in $(seq 1 "$shards"); do shard_files+=("$dir/shard_$i.json"); done
merge_csv=()
[[ -n $csv ]] && merge_csv=(--csv "$csv")
"$pcdist" merge "${shard_files[@]}" --out "$out" "${merge_csv[@]}"
echo "parallel_evaluate.sh: $shards shards -> $out"

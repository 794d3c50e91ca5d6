#!/usr/bin/env bash
# A data set evaluated as a Slurm job array: one array task per shard, then `pcdist merge`.
#   sbatch --array=1-N scripts/slurm/evaluate.sbatch RESULT.json --pred-dir P --gt-dir G [evaluate options]
#   (after all tasks:) build/cli/pcdist merge RESULT.json.shards/shard_*.json --out RESULT.json [--csv RESULT.csv]
# or let Slurm run the merge:
#   jid=$(sbatch --parsable --array=1-N scripts/slurm/evaluate.sbatch RESULT.json --pred-dir P --gt-dir G)
#   sbatch --dependency=afterok:$jid --wrap "build/cli/pcdist merge RESULT.json.shards/shard_*.json --out RESULT.json --csv RESULT.csv"
# Each task scores the scans of shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT (by file name) with
# the CPUs it asks for (--cpus-per-task): --threads $SLURM_CPUS_PER_TASK and OMP_NUM_THREADS, unless the
# options hold --threads. A task that is killed (time limit, pre-emption) and requeued resumes: its
# finished scans are journalled in shard_I.json.partial. Set PCDIST to the binary (default: build/cli/pcdist
# of the submit folder). Adjust the resources to your cluster; the defaults fit ~250 KITTI scans per task.
#SBATCH --job-name=pcdist-evaluate
#SBATCH --cpus-per-task=8
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=pcdist-evaluate-%A_%a.log
set -euo pipefail
out=${1:?usage: sbatch --array=1-N evaluate.sbatch RESULT.json EVALUATE-OPTIONS...}
shift
: "${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=1-N}"
: "${SLURM_ARRAY_TASK_COUNT:?run as a job array: sbatch --array=1-N}"
pcdist=${PCDIST:-${SLURM_SUBMIT_DIR:-$PWD}/build/cli/pcdist}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
user_threads=0
for arg in "$@"; do [[ $arg == --threads || $arg == --threads=* ]] && user_threads=1; done
((user_threads)) || set -- "$@" --threads "$OMP_NUM_THREADS"
mkdir -p "$out.shards"
"$pcdist" evaluate "$@" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --out "$out.shards/shard_$SLURM_ARRAY_TASK_ID.json"

#!/bin/bash
# The paper sweep split over a Slurm job array: task I of N runs shard I/N into its own DB;
# a last job merges them into one experiment equal to a single-machine run.
#
#   sbatch configs/slurm/paper-array.sbatch                 # 8 shards (--array=0-7)
#   sbatch --array=0-31 configs/slurm/paper-array.sbatch    # any N: the array size is the shard count
#   # when all tasks are done (or chain it: sbatch --dependency=afterok:<jobid> ...):
#   ladder merge results/paper.db results/shards/paper-*.db
#
# A task that was killed (time limit, preemption) continues with --resume, skipping the points its
# DB already holds: `scontrol requeue <jobid>_<index>`, or resubmit only that index with the shard
# count given, e.g. `sbatch --array=5 --export=ALL,SHARDS=8 configs/slurm/paper-array.sbatch`.
#
# Environment: LADDER (default: ladder on PATH), CONFIG (default configs/paper.toml), OUT_DIR
# (default results/shards), SHARDS (default: the size of the array). Run from the project folder
# (or set CONFIG and OUT_DIR to absolute paths); create results/shards first, Slurm writes the
# task logs there.
#SBATCH --job-name=ladder-paper
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=results/shards/slurm-%A_%a.out
#SBATCH --requeue
set -euo pipefail

LADDER=${LADDER:-ladder}
CONFIG=${CONFIG:-configs/paper.toml}
OUT_DIR=${OUT_DIR:-results/shards}
: "${SLURM_ARRAY_TASK_ID:?run this with sbatch as a job array}"
if [ -n "${SHARDS:-}" ]; then
  COUNT=$SHARDS      # given: the task id is the shard index
  INDEX=$SLURM_ARRAY_TASK_ID
else
  COUNT=${SLURM_ARRAY_TASK_COUNT:-$(( ${SLURM_ARRAY_TASK_MAX:-0} - ${SLURM_ARRAY_TASK_MIN:-0} + 1 ))}
  INDEX=$(( SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0} ))
fi
mkdir -p "$OUT_DIR"
DB="$OUT_DIR/paper-$INDEX-of-$COUNT.db"

RESUME=()
if [ -f "$DB" ]; then
  RESUME=(--resume)  # a requeued or resubmitted task continues where it stopped
fi
exec "$LADDER" run "$CONFIG" --db "$DB" --shard "$INDEX/$COUNT" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet "${RESUME[@]}"

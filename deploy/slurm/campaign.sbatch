#!/bin/bash
# deploy/slurm/campaign.sbatch — one task of a graze campaign as a Slurm job
# array: task i of N runs shard i/N (graze run --shard auto reads the array's
# variables) into its own store on shared storage, GRAZE_OUT/shard-i.db.
#
#   export GRAZE=/path/to/graze GRAZE_OUT=/shared/campaign GRAZE_GENERATOR=sphere/grazing \
#          GRAZE_COUNT=1e9 [GRAZE_SEED=1 GRAZE_ROUTINES='sphere/*' GRAZE_CHUNK=100000]
#   array=$(sbatch --parsable --array=0-99 deploy/slurm/campaign.sbatch)
#   sbatch --dependency=afterok:$array deploy/slurm/merge.sbatch
#
# One store per task, not one shared store: SQLite's WAL needs shared memory
# between its writers, which NFS and most cluster filesystems do not give
# (sqlite.org/wal.html), and one store per task needs no locking at all.
# A task that is requeued or resubmitted resumes its own store (--resume).
# The values are passed to graze as arguments only: nothing is evaluated.
#SBATCH --job-name=graze-campaign
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --output=graze-campaign-%A_%a.out
set -euo pipefail
: "${GRAZE:?set GRAZE to the graze binary}" "${GRAZE_OUT:?set GRAZE_OUT to a shared folder}"
: "${GRAZE_GENERATOR:?set GRAZE_GENERATOR}" "${GRAZE_COUNT:?set GRAZE_COUNT}"
: "${SLURM_ARRAY_TASK_ID:?submit this script as a job array (sbatch --array=0-N)}"
mkdir -p "$GRAZE_OUT"
db="$GRAZE_OUT/shard-$SLURM_ARRAY_TASK_ID.db"
args=(run --generator "$GRAZE_GENERATOR" --count "$GRAZE_COUNT" --seed "${GRAZE_SEED:-1}"
      --routines "${GRAZE_ROUTINES:-*}" --chunk "${GRAZE_CHUNK:-5000}" --shard auto
      --threads "${SLURM_CPUS_PER_TASK:-1}" --db "$db" --json "$GRAZE_OUT/shard-$SLURM_ARRAY_TASK_ID.json" --quiet)
[ -f "$db" ] && args+=(--resume)
exec "$GRAZE" "${args[@]}"

#!/bin/bash
# deploy/slurm/merge.sbatch — after the array (sbatch --dependency=afterok:ID):
# merge every task's store into GRAZE_OUT/campaign.db and write the report
# (report.html, report.md, report.json). A task whose store is missing or
# stopped part-way is named in the report ("1 of 100 shards missing (37)").
# With afterok this job runs only when every task succeeded; submit it with
# --dependency=afterany:ID to get the report (naming the failed shards) anyway.
#SBATCH --job-name=graze-merge
#SBATCH --ntasks=1
#SBATCH --output=graze-merge-%j.out
set -euo pipefail
: "${GRAZE:?set GRAZE to the graze binary}" "${GRAZE_OUT:?set GRAZE_OUT to the folder of the campaign}"
shopt -s nullglob
stores=("$GRAZE_OUT"/shard-*.db)
[ ${#stores[@]} -gt 0 ] || { echo "merge.sbatch: no shard-*.db in $GRAZE_OUT" >&2; exit 2; }
rm -f "$GRAZE_OUT/campaign.db" "$GRAZE_OUT/campaign.db-wal" "$GRAZE_OUT/campaign.db-shm"
"$GRAZE" merge "${stores[@]}" --into "$GRAZE_OUT/campaign.db"
exec "$GRAZE" report "$GRAZE_OUT/campaign.db" --html "$GRAZE_OUT/report.html" --md "$GRAZE_OUT/report.md" \
  --json "$GRAZE_OUT/report.json"

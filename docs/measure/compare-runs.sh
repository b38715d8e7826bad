#!/bin/sh
# docs/measure/compare-runs.sh — whether two graze binaries give the same
# figures (a change to the campaign's bookkeeping must not move one): every
# generator `graze list` names (and CGAL's elephant from BUILD/meshes), each
# family's built-in routines, COUNT cases, seed 1, run by both into a summary
# without a store and into a store, then compared by compare-audits.py
# (summaries routine by routine with timing aside, and the stores' findings).
# Usage: docs/measure/compare-runs.sh BEFORE AFTER [BUILD] [COUNT]
set -eu
before=$(realpath "$1") after=$(realpath "$2")
shift 2
default_count=1000
. "$(dirname "$0")/common.sh"
gens=$("$after" list | awk '/^generators:/{g=1; next} /^transformed/{g=0} g && NF && $1 !~ /@/ {print $1}')
for side in A B; do
  bin=$before
  [ "$side" = B ] && bin=$after
  mkdir -p "$out/$side"
  for g in $gens mesh/file:elephant.off; do
    f=$(echo "$g" | tr '/:' '--')
    for mode in plain store; do
      set -- --routines "${g%%/*}/*" --generator "$g" --count "$count" --seed 1 --chunk 250 --quiet
      [ "$mode" = store ] && set -- "$@" --db "$out/$side/campaign.db"
      (cd "$build/meshes" && "$bin" run "$@" --json "$out/$side/$f-$mode.json" 2>>"$out/log") ||
        { echo "compare-runs.sh: $bin run --generator $g failed:" >&2; tail -5 "$out/log" >&2; exit 1; }
    done
  done
done
python3 "$(dirname "$0")/compare-audits.py" "$out/A" "$out/B"

# docs/measure/common.sh — sourced by the scripts here after they set
# default_count: BUILD and COUNT from their arguments (an absolute build
# folder: a script may run graze from another folder), graze, and a scratch
# folder $out removed on exit; run_each runs a family's generators, and
# tables.py (beside this file) loads their summaries and prints a grid.
build=$(cd "${1:-build}" && pwd)
count=${2:-$default_count}
graze="$build/bin/graze"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# run_each FAMILY ROUTINES "GEN..." [graze run options...]: each FAMILY/GEN's
# summary in $out/GEN.json, COUNT cases, seed 1.
run_each() {
  fam=$1 routines=$2 gens=$3
  shift 3
  for g in $gens; do
    "$graze" run "$@" --generator "$fam/$g" --routines "$routines" --count "$count" --seed 1 --json "$out/$g.json" --quiet
  done
}

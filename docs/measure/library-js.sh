#!/bin/sh
# docs/measure/library-js.sh — the JavaScript libraries' tables of
# docs/libraries.md (plugins/js, run by Node through the worker protocol):
# cracks on mesh/seams, Rapier's ball and Babylon's plane on their families'
# generators, each beside a built-in routine of the same type.
# Usage: docs/measure/library-js.sh [BUILD] [COUNT]
set -eu
default_count=20000
. "$(dirname "$0")/common.sh"
js=plugins/js
run() {  # generator, routines, plugins...
  g=$1 r=$2
  shift 2
  f=$(printf '%s' "$g" | tr '/' '-')
  "$graze" run "$@" --routines "$r" --generator "$g" --count "$count" --seed 1 --json "$out/$f.json" --quiet
}
all="--plugin $js/three.mjs --plugin $js/three-mesh-bvh.mjs --plugin $js/babylon.mjs --plugin $js/rapier.mjs"
# shellcheck disable=SC2086  # $all is a list of options
run mesh/seams 'mesh/three.*,mesh/three-mesh-bvh.*,mesh/babylon.*,mesh/rapier.*,mesh/watertight/f32,mesh/watertight/f64' $all
for g in uniform grazing far near-surface; do
  run "sphere/$g" 'sphere/rapier.*,sphere/three.*,sphere/geometric-stable/f32,sphere/geometric-stable/f64' \
    --plugin "$js/rapier.mjs" --plugin "$js/three.mjs"
done
for g in uniform near-parallel far; do
  run "plane/$g" 'plane/babylon.*,plane/textbook/f64,plane/compensated/f64' --plugin "$js/babylon.mjs"
done
python3 - "$(dirname "$0")" "$out" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from tables import grid, load
d = sys.argv[2]
m = load(d, "mesh-seams")
print("| routine | seams | cracks | false hits | false misses | both triangles reported | bits max |")
print("|---|---|---|---|---|---|---|")
for n, r in m.items():
    print(f"| `{n}` | {r['seams']} | {r['cracks']} | {r['false_hit']} | {r['false_miss']} | {r['double_reports']} | {r['bits']['max']:.1f} |")
print()
for fam, gens in (("sphere", ["uniform", "grazing", "far", "near-surface"]), ("plane", ["uniform", "near-parallel", "far"])):
    runs = {g: load(d, f"{fam}-{g}") for g in gens}
    grid(runs, gens, lambda r: "0" if r["misclassified"] == 0 else f"{100 * r['misclassified'] / r['strict']:.3g}%",
         heading=lambda g: f"`{fam}/{g}`")
    print()
PY

#!/bin/sh
# docs/measure/box-table.sh — the box family's table of docs/concepts.md:
# each box routine's false hits and false misses (the misses are the holes a
# BVH node test leaves) on each box generator, f32 and f64.
# Usage: docs/measure/box-table.sh [BUILD] [COUNT]
set -eu
default_count=100000
. "$(dirname "$0")/common.sh"
gens="uniform edges axis-parallel origin-on flat grazing far"
run_each box 'box/*/f32,box/*/f64' "$gens"
python3 - "$(dirname "$0")" "$out" $gens <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from tables import grid, load
d, gens = sys.argv[2], sys.argv[3:]
runs = {g: load(d, g) for g in gens}
grid(runs, gens, lambda r: "0" if r["false_hit"] + r["false_miss"] == 0 else f"{r['false_hit']} / **{r['false_miss']}**")
PY

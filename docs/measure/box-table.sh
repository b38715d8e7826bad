#!/bin/sh
# docs/measure/box-table.sh — the box family's table of docs/concepts.md:
# each box routine's false hits and false misses (the misses are the holes a
# BVH node test leaves) on each box generator, f32 and f64.
# Usage: docs/measure/box-table.sh [BUILD] [COUNT]
set -eu
default_count=100000
. "$(dirname "$0")/common.sh"
gens="uniform edges axis-parallel origin-on flat grazing far"
for g in $gens; do
  "$graze" run --generator "box/$g" --count "$count" --seed 1 --routines 'box/*/f32,box/*/f64' --json "$out/$g.json" --quiet
done
python3 - "$out" $gens <<'PY'
import json, sys
d, gens = sys.argv[1], sys.argv[2:]
runs = {g: {r["routine"]: r for r in json.load(open(f"{d}/{g}.json"))["routines"]} for g in gens}
print("| routine | " + " | ".join(f"`{g}`" for g in gens) + " |")
print("|---|" + "---|" * len(gens))
for n in runs[gens[0]]:
    cells = []
    for g in gens:
        r = runs[g][n]
        cells.append("0" if r["false_hit"] + r["false_miss"] == 0 else f"{r['false_hit']} / **{r['false_miss']}**")
    print(f"| `{n}` | " + " | ".join(cells) + " |")
PY

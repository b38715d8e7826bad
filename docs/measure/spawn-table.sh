#!/bin/sh
# docs/measure/spawn-table.sh — the spawned-ray table of docs/concepts.md:
# every offset strategy on every spawn generator, leaks and self-hits as %
# of the spawned rays judged, f64 (f32 in brackets), and the missed shadows
# and wrong objects of 1% or more (f64).
# Usage: docs/measure/spawn-table.sh [BUILD] [COUNT]
set -eu
default_count=10000
. "$(dirname "$0")/common.sh"
gens="terminator thin-wall nested plane-far scale"
run_each spawn 'spawn/*' "$gens"
python3 - "$(dirname "$0")" "$out" $gens <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from tables import load
d, gens = sys.argv[2], sys.argv[3:]
runs = {g: load(d, g) for g in gens}
strategies = []
for n in runs[gens[0]]:
    s = n.split("/")[1]
    if s not in strategies:
        strategies.append(s)
pct = lambda r, k: 100 * r[k] / r["spawned"] if r["spawned"] else 0.0
print("| strategy | " + " | ".join(gens) + " | also |")
print("|---|" + "---|" * (len(gens) + 1))
for s in strategies:
    cells, also = [], []
    for g in gens:
        a, b = runs[g][f"spawn/{s}/f64"], runs[g][f"spawn/{s}/f32"]
        cells.append(f"{pct(a, 'leaks'):.1f} / {pct(a, 'self_hits'):.1f} ({pct(b, 'leaks'):.1f} / {pct(b, 'self_hits'):.1f})")
        ms, wo = pct(a, "missed_shadows"), pct(a, "wrong_objects")
        if ms >= 1 or wo >= 1:
            also.append(f"{g}: {ms:.1f}% missed shadows, {wo:.1f}% wrong objects")
    print(f"| `{s}` | " + " | ".join(cells) + " | " + "; ".join(also) + " |")
PY

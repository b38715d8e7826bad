#!/bin/sh
# docs/measure/library-polyhedra.sh — the library polyhedron table of
# docs/libraries.md: Bullet's and ODE's ray casts against convex shapes beside
# the lecture's clipping, misclassified of the strict cases (and of the
# cases inside each routine's contract), per generator.
# Usage: docs/measure/library-polyhedra.sh [BUILD] [COUNT]
set -eu
default_count=100000
. "$(dirname "$0")/common.sh"
gens="boxes uniform edges near-parallel far origin-on"
for g in $gens; do
  "$graze" run --plugin "$build/plugins/bullet.so" --plugin "$build/plugins/ode.so" \
    --routines 'polyhedron/bullet.*,polyhedron/ode.*,polyhedron/lecture/f32,polyhedron/lecture/f64' \
    --generator "polyhedron/$g" --count "$count" --seed 1 --json "$out/$g.json" --quiet
done
python3 - "$out" $gens <<'PY'
import json, sys
d, gens = sys.argv[1], sys.argv[2:]
runs = {g: {r["routine"]: r for r in json.load(open(f"{d}/{g}.json"))["routines"]} for g in gens}
names = sorted({n for g in gens for n in runs[g]}, key=lambda n: (n.startswith("polyhedron/lecture"), n))
print("| routine | " + " | ".join(f"`{g}`" for g in gens) + " |")
print("|---|" + "---|" * len(gens))
for n in names:
    cells = []
    for g in gens:
        r = runs[g].get(n)
        if r is None or r["strict"] == 0:
            cells.append("—")
            continue
        m, s = r["misclassified"], r["strict"]
        cell = "0" if m == 0 else f"{100 * m / s:.3g}%"
        if r.get("outside_contract"):
            cell += f" ({r['outside_contract']} outside contract)"
        cells.append(cell)
    print(f"| `{n}` | " + " | ".join(cells) + " |")
PY

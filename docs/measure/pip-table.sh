#!/bin/sh
# docs/measure/pip-table.sh — the point-in-polygon family's table of
# docs/concepts.md: each routine's misclassified cases of its strict ones
# (for a two-valued test the boundary points are not judged; for
# Hormann–Agathos, three-valued, they are: a wrong boundary answer counts)
# on each generator; with the library plugins of BUILD that have such
# routines (CGAL's bounded_side_2, Boost.Geometry's within and covered_by,
# GEOS's prepared contains and covers and its relate) and, when Node.js and
# the npm packages (plugins/js: npm ci) are there, the JavaScript libraries
# (point-in-polygon, Turf.js, d3-polygon, robust-point-in-polygon), each
# judged by the boundary contract it states; then, for the routines that
# state none, what they answer on the boundary.
# Usage: docs/measure/pip-table.sh [BUILD] [COUNT]
set -eu
default_count=20000
. "$(dirname "$0")/common.sh"
gens="uniform edges level beside holes gis spikes"
set --
for p in cgal boost geos; do [ -e "$build/plugins/$p.so" ] && set -- "$@" --plugin "$build/plugins/$p.so"; done
js="$(dirname "$0")/../../plugins/js"
if command -v node >/dev/null && [ -d "$js/node_modules/point-in-polygon" ]; then
  for p in pip turf d3-polygon robust-pip; do set -- "$@" --plugin "$js/$p.mjs"; done
fi
run_each point-in-polygon 'point-in-polygon/*' "$gens" "$@"
python3 - "$(dirname "$0")" "$out" $gens <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from tables import grid, load
d, gens = sys.argv[2], sys.argv[3:]
runs = {g: load(d, g) for g in gens}
def cell(r):
    if r is None or r["strict"] == 0:
        return "—"
    m = r["misclassified"]
    return f"{m} of {r['strict']}" if m == 0 else f"**{m}** of {r['strict']}"
grid(runs, gens, cell, heading=lambda g: f"`{g}`")
# The routines that promise nothing on the boundary: what they answer there
# (boundary_hits: answered inside) on the points exactly on edges and at
# vertices of `edges`, and on `holes` (a hole's edges and vertices).
print()
print("| routine (no boundary contract) | `edges`: boundary points answered inside | `holes`: the same |")
print("|---|---|---|")
for n, r in runs["edges"].items():
    if r["boundary"] == 0:
        continue
    h = runs["holes"].get(n)
    cells = [f"{x['boundary_hits']} of {x['boundary']}" if x and x["boundary"] else "—" for x in (r, h)]
    print(f"| `{n}` | {cells[0]} | {cells[1]} |")
PY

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
run_each polyhedron 'polyhedron/bullet.*,polyhedron/ode.*,polyhedron/lecture/f32,polyhedron/lecture/f64' "$gens" \
  --plugin "$build/plugins/bullet.so" --plugin "$build/plugins/ode.so"
python3 - "$(dirname "$0")" "$out" $gens <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from tables import grid, load
d, gens = sys.argv[2], sys.argv[3:]
runs = {g: load(d, g) for g in gens}
names = sorted({n for g in gens for n in runs[g]}, key=lambda n: (n.startswith("polyhedron/lecture"), n))


def cell(r):
    if r is None or r["strict"] == 0:
        return "—"
    m, s = r["misclassified"], r["strict"]
    c = "0" if m == 0 else f"{100 * m / s:.3g}%"
    if r.get("outside_contract"):
        c += f" ({r['outside_contract']} outside contract)"
    return c


grid(runs, gens, cell, names)
PY

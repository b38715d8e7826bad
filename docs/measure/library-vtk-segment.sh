#!/bin/sh
# docs/measure/library-vtk-segment.sh — the effect of the segment's length
# on VTK's answers (docs/libraries.md): the vtk plugin casts o → o + L d (L
# twice the farthest point's distance in units of |d|, plus one), and
# GRAZE_VTK_SEGMENT_SCALE multiplies L (by 3, 10^3, 10^6, 10^12: a power of
# two would scale VTK's parameter exactly and show nothing). At each scale, on mesh/seams a
# locator at tolerance 0 and at 1e-12 of the model's size and the OBB tree's
# every-hit query (cracks, false hits, false misses of strict rays; the
# error's p99 and max in bits), and vtkTriangle on polygon/uniform and
# polygon/edges (misclassified of strict; p99 and max bits).
# Usage: docs/measure/library-vtk-segment.sh [BUILD] [COUNT]
set -eu
default_count=20000
. "$(dirname "$0")/common.sh"
vtk="$build/plugins/vtk.so"
[ -f "$vtk" ] || { echo "library-vtk-segment.sh: no $vtk (libvtk9-dev not installed?)" >&2; exit 1; }
for scale in 1 3 1000 1000000 1000000000000; do
  GRAZE_VTK_SEGMENT_SCALE=$scale "$graze" run --plugin "$vtk" --generator mesh/seams --count "$count" --seed 1 \
    --routines 'mesh/vtk.obbtree-tol-0/*,mesh/vtk.obbtree-tol-1e-12/*,mesh/vtk.cell-locator-tol-1e-12/*,mesh/vtk.obbtree-all/*' \
    --json "$out/seams-$scale.json" --quiet 2>>"$out/log"
  for g in uniform edges; do
    GRAZE_VTK_SEGMENT_SCALE=$scale "$graze" run --plugin "$vtk" --generator "polygon/$g" --count "$count" --seed 1 \
      --routines 'polygon/vtk.triangle/*' --json "$out/$g-$scale.json" --quiet 2>>"$out/log"
  done
done
python3 - "$out" <<'PY'
import json, math, os, sys
d = sys.argv[1]
scales = ["1", "3", "1000", "1000000", "1000000000000"]
def label(s):
    return "L" if s == "1" else "%g L" % int(s)
def load(name):
    return {r["routine"]: r for r in json.load(open(os.path.join(d, name + ".json")))["routines"]}
def bits(r):
    b = r["bits"]
    return "—" if r.get("errors_measured", 1) == 0 else f"{b['p99']:.2f} / {b['max']:.2f}"
print("| segment | routine (`mesh/seams`) | cracks, false hits, false misses | bits p99 / max |")
print("|---|---|---|---|")
for s in scales:
    for name, r in load("seams-" + s).items():
        print(f"| {label(s)} | `{name}` | {r['cracks']}, {r['false_hit']}, {r['false_miss']} of {r['strict']} | {bits(r)} |")
print()
print("| segment | `polygon/vtk.triangle/f64` on `polygon/uniform`: misclassified, bits p99 / max | on `polygon/edges` |")
print("|---|---|---|")
for s in scales:
    cells = []
    for g in ("uniform", "edges"):
        r = load(g + "-" + s)["polygon/vtk.triangle/f64"]
        cells.append(f"{r['misclassified']} of {r['strict']}, {bits(r)}")
    print(f"| {label(s)} | " + " | ".join(cells) + " |")
PY

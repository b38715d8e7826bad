#!/bin/sh
# docs/measure/library-vtk.sh — the VTK table of docs/libraries.md: every
# locator of the vtk plugin at each tolerance (relative to the model's size)
# on mesh/seams (rays through shared edges and vertices), mesh/node-faces
# (axis-aligned split quads, rays on and 2^-k beside the grid lines) and
# CGAL's elephant (build/meshes/elephant.off, which ./bootstrap.sh puts
# there): its cracks (a ray through a seam answered a miss), false hits
# (rays the exact oracle says miss) and false misses, of its strict rays.
# Usage: docs/measure/library-vtk.sh [BUILD] [COUNT]   (the elephant: COUNT / 4 rays)
set -eu
default_count=20000
. "$(dirname "$0")/common.sh"
vtk="$build/plugins/vtk.so"
[ -f "$vtk" ] || { echo "library-vtk.sh: no $vtk (libvtk9-dev not installed?)" >&2; exit 1; }
for g in seams node-faces; do
  "$graze" run --plugin "$vtk" --generator "mesh/$g" --routines 'mesh/vtk.*' --count "$count" --seed 1 \
    --json "$out/$g.json" --quiet
done
(cd "$build/meshes" && "$graze" run --plugin "$vtk" --generator mesh/file:elephant.off --routines 'mesh/vtk.*' \
  --count "$((count / 4))" --seed 1 --json "$out/elephant.json" --quiet)
python3 - "$out" <<'PY'
import json, os, sys
d = sys.argv[1]
runs = {g: {r["routine"]: r for r in json.load(open(os.path.join(d, g + ".json")))["routines"]}
        for g in ("seams", "node-faces", "elephant")}
print("| routine | `mesh/seams`: cracks, false hits, false misses | `mesh/node-faces` | elephant |")
print("|---|---|---|---|")
for name, r in runs["seams"].items():
    cells = []
    for g in ("seams", "node-faces", "elephant"):
        x = runs[g][name]
        cells.append(f"{x['cracks']}, {x['false_hit']}, {x['false_miss']} of {x['strict']}")
    print(f"| `{name}` | " + " | ".join(cells) + " |")
PY
# The tolerance's price: mesh/rim (rays 2^-k of the spacing outside a flat
# grid's outer edge, exact misses, and inside it), every locator, the false
# hits and the offsets at which rays outside the rim are answered a hit.
"$graze" run --plugin "$vtk" --generator mesh/rim --routines 'mesh/vtk.*,mesh/watertight/f64' --count "$count" \
  --seed 1 --json "$out/rim.json" --quiet
python3 - "$out/rim.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print("\n| routine | false hits (rays outside the rim) | cracks, false misses | rays outside it answered a hit, at offsets |")
print("|---|---|---|---|")
for r in d["routines"]:
    b = {int(x["value"]): x for x in r["by_sweep"]["buckets"]}
    ks = [k for k, x in sorted(b.items()) if x["false_hit"] > 0]
    span = "none" if not ks else f"2^-{min(ks)} to 2^-{max(ks)} of the spacing"
    print(f"| `{r['routine']}` | {r['false_hit']} of {r['strict']} | {r['cracks']}, {r['false_miss']} | {span} |")
PY
# VTK's single primitives beside the built-ins of their families, on the
# generators where their tests fail: misclassified of strict, and bits max.
python3 - "$graze" "$vtk" "$count" <<'PY'
import json, subprocess, sys, tempfile, os
graze, vtk, n = sys.argv[1], sys.argv[2], sys.argv[3]
rows = [("polygon/edges", "polygon/vtk.*,polygon/watertight/f64"),
        ("polygon/near-parallel", "polygon/vtk.*,polygon/watertight/f64"),
        ("plane/near-parallel", "plane/vtk.*,plane/textbook/f64"),
        ("plane/far", "plane/vtk.*,plane/textbook/f64"),
        ("box/edges", "box/vtk.*,box/williams/f64"),
        ("box/grazing", "box/vtk.*,box/williams/f64"),
        ("point-in-polygon/edges", "point-in-polygon/vtk.*,point-in-polygon/crossing/f64"),
        ("point-in-polygon/gis", "point-in-polygon/vtk.*,point-in-polygon/crossing/f64")]
print("\n| generator | routine | misclassified of strict | bits max |")
print("|---|---|---|---|")
with tempfile.TemporaryDirectory() as d:
    for gen, routines in rows:
        f = os.path.join(d, "s.json")
        subprocess.run([graze, "run", "--plugin", vtk, "--generator", gen, "--routines", routines, "--count", n,
                        "--seed", "1", "--json", f, "--quiet"], check=True, stderr=subprocess.DEVNULL)
        for r in json.load(open(f))["routines"]:
            bits = r["bits"]["max"] if r.get("errors_measured") else None
            print(f"| `{gen}` | `{r['routine']}` | {r['misclassified']} of {r['strict']} | "
                  f"{'—' if bits is None else f'{bits:.1f}'} |")
PY

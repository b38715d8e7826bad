#!/bin/sh
# docs/measure/bvh-table.sh — the BVH table of docs/concepts.md: each BVH
# routine's traversal misses (a box on the ray's path rejected it where the
# triangle test alone hits) and cracks on mesh/seams, on the mesh/seams cases
# whose direction has no negative zero or subnormal component, on CGAL's
# elephant (Debian's libcgal-dev data), and on mesh/node-faces (axis-aligned
# quads: flat node boxes touching along the grid lines; there the false
# misses instead of the cracks).
# Usage: docs/measure/bvh-table.sh [BUILD] [COUNT]
set -eu
default_count=20000
. "$(dirname "$0")/common.sh"
routines='mesh/bvh-*,mesh/watertight/f32,mesh/watertight/f64'
"$graze" run --generator mesh/seams --routines "$routines" --count "$count" --seed 1 --json "$out/seams.json" --quiet
"$graze" run --generator mesh/node-faces --routines "$routines" --count "$count" --seed 1 --json "$out/faces.json" --quiet
"$graze" cases mesh/seams --count "$count" --seed 1 | grep -v -e '"-0x0p+0"' -e '"-0x0\.' > "$out/positive.jsonl"
"$graze" run --cases "$out/positive.jsonl" --routines "$routines" --json "$out/positive.json" --quiet
[ -s "$build/meshes/elephant.off" ] || { mkdir -p "$build/meshes"
  tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -O data/meshes/elephant.off > "$build/meshes/elephant.off"; }
(cd "$build/meshes" && "$graze" run --generator mesh/file:elephant.off --routines "$routines" --count "$count" --seed 1 \
  --json "$out/elephant.json" --quiet)
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
runs = [("`mesh/seams`", "seams"), ("its cases without a −0 or subnormal negative direction component", "positive"),
        ("`mesh/file:elephant.off`", "elephant"), ("`mesh/node-faces`", "faces")]
data = {k: {r["routine"]: r for r in json.load(open(f"{d}/{k}.json"))["routines"]} for _, k in runs}
first = data["seams"]
print("| routine | " + " | ".join(f"{t} ({next(iter(data[k].values()))['cases']} cases)" for t, k in runs) + " |")
print("|---|" + "---|" * len(runs))
for name in first:
    cells = []
    for _, k in runs:
        r = data[k][name]
        tm = r.get("traversal_misses")
        rest = f" / {r['false_miss']} false misses" if k == "faces" else f" / {r['cracks']} of {r['seams']}"
        cells.append(("—" if tm is None else f"**{tm}**") + rest)
    print(f"| `{name}` | " + " | ".join(cells) + " |")
PY

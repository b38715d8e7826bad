#!/bin/sh
# docs/measure/ulpmap-table.sh — the ulp maps of docs/concepts.md ("ULP
# maps"): every point-in-polygon routine (and the library plugins of BUILD
# and plugins/js that have some) on the 256 x 256 grid of adjacent numbers
# around a point on a long diagonal edge — the triangle (-12, -12), (12, 12),
# (12, -12) and the point (0.5, 0.5), Kettner et al.'s orientation example
# as an inside test — its wrong answers counted per class. With IMAGES, the
# maps' images are kept there.
# Usage: docs/measure/ulpmap-table.sh [BUILD] [IMAGES]
set -eu
default_count=0
. "$(dirname "$0")/common.sh"
img=${2:-$out/img}
set --
for p in cgal boost geos; do [ -e "$build/plugins/$p.so" ] && set -- "$@" --plugin "$build/plugins/$p.so"; done
js="$(dirname "$0")/../../plugins/js"
if command -v node >/dev/null && [ -d "$js/node_modules/point-in-polygon" ]; then
  for p in pip turf d3-polygon robust-pip; do set -- "$@" --plugin "$js/$p.mjs"; done
fi
"$graze" ulpmap "$@" '{"kind":"point-in-polygon","id":"diagonal","point":[0.5,0.5],"polygon":[[-12,-12],[12,12],[12,-12]]}' \
  --routines 'point-in-polygon/*' --size 256 --png "$img" --json "$out/maps.json" >/dev/null 2>&1
python3 - "$out/maps.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["maps"][0]
print("| routine | grid | false inside | false outside | wrong boundary | not judged (on the edge) |")
print("|---|---|---|---|---|---|")
for r in m["routines"]:
    p = r["pixels"]
    print(f"| `{r['routine']}` | {r['grid']} | {p['false_hit']} | {p['false_miss']} | {p['wrong_boundary']} | {p['boundary']} |")
PY

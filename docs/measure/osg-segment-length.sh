#!/bin/sh
# docs/measure/osg-segment-length.sh — OpenSceneGraph's crack rate on the
# mesh/seams cases against the length of the segment the adapter casts
# (plugins/osg/osg.cpp: L, scaled by GRAZE_OSG_SEGMENT_SCALE), for
# docs/libraries.md. Usage: docs/measure/osg-segment-length.sh [BUILD] [COUNT]
set -eu
default_count=100000
. "$(dirname "$0")/common.sh"
plugin="$build/plugins/osg.so"
printf '| segment | %s | %s | %s |\n|---|---|---|---|\n' linesegment linesegment-kdtree linesegment-float
for scale in 0.5 1 2 4 16 64; do
  GRAZE_OSG_SEGMENT_SCALE=$scale "$graze" run --plugin "$plugin" --routines 'mesh/osg.*' --generator mesh/seams \
    --count "$count" --seed 1 --json "$out/s.json" --quiet
  python3 - "$out/s.json" "$scale" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
by = {r["routine"].split(".")[1].split("/")[0]: r for r in s["routines"]}
cells = []
for name in ("linesegment", "linesegment-kdtree", "linesegment-float"):
    r = by[name]
    cells.append(f"{r['cracks']} of {r['seams']} ({100 * r['cracks'] / r['seams']:.2f}%)")
scale = sys.argv[2]
print(f"| {'L' if scale == '1' else scale + ' L'} | " + " | ".join(cells) + " |")
PY
done

#!/bin/sh
# docs/measure/library-elephant.sh — the real-mesh table of docs/libraries.md:
# every mesh routine (built-in and the C/C++ library plugins) on CGAL's
# elephant (build/meshes/elephant.off, which ./bootstrap.sh puts there).
# Usage: docs/measure/library-elephant.sh [BUILD] [COUNT]
set -eu
default_count=10000
. "$(dirname "$0")/common.sh"
plugins=""
for p in embree bullet ode cgal osg; do
  [ -f "$build/plugins/$p.so" ] && plugins="$plugins --plugin $build/plugins/$p.so"
done
# shellcheck disable=SC2086  # $plugins is a list of options
(cd "$build/meshes" && "$graze" run $plugins --generator mesh/file:elephant.off --routines 'mesh/*' \
  --count "$count" --seed 1 --json "$out/s.json" --quiet)
python3 - "$out/s.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
# The library routines, and two built-ins for comparison (f32 and f64).
keep = lambda n: "." in n.split("/")[1] or (n.split("/")[1] in ("watertight", "moller-trumbore") and not n.endswith("f80"))
rows = sorted((r for r in s["routines"] if keep(r["routine"])), key=lambda r: ("." not in r["routine"].split("/")[1], r["type"], r["routine"]))
print("| routine | seams | cracks | false hits | false misses | bits max |")
print("|---|---|---|---|---|---|")
for r in rows:
    name = r["routine"] + ("" if "." in r["routine"].split("/")[1] else " (built-in)")
    bits = r.get("bits", {}).get("max")
    print(f"| `{name}` | {r['seams']} | {r['cracks']} | {r['false_hit']} | {r['false_miss']} | "
          f"{'—' if bits is None else f'{bits:.1f}'} |")
PY

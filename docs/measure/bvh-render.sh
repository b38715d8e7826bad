#!/bin/sh
# docs/measure/bvh-render.sh — the drawn holes of docs/concepts.md ("The
# holes drawn"): every BVH routine's traversal misses in pixels, on the
# built-in symmetric sphere and on CGAL's elephant (Debian's libcgal-dev
# data) seen from 2, 2^10 and 2^16 away (256 x 192 pixels, an axis camera
# framing it; the scene files are written here).
# Usage: docs/measure/bvh-render.sh [BUILD]
set -eu
default_count=0
. "$(dirname "$0")/common.sh"
[ -s "$build/meshes/elephant.off" ] || { mkdir -p "$build/meshes"
  tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -O data/meshes/elephant.off > "$build/meshes/elephant.off"; }
"$graze" render builtin:symmetric-sphere --png "$out/img" --routines 'mesh/bvh-*' --json "$out/symmetric.json" >/dev/null
for e in 1 10 16; do
  # The elephant lies in [-0.37, 0.37] x [-0.5, 0.5] x [-0.31, 0.31]: the eye
  # 2^e from its centre on -z, the screen 1 in front of it, its pixel step
  # 0x1.8p-9 / 2^(e-1) (the view 1.1 high at the elephant).
  python3 - "$e" "$build/meshes/elephant.off" > "$out/elephant-$e.json" <<'PY'
import json, sys
e, path = int(sys.argv[1]), sys.argv[2]
s = float.fromhex("0x1.8p-9") * 2.0 ** (1 - e)
eye = -2.0 ** e
print(json.dumps({"objects": [{"kind": "mesh", "mesh_file": path}],
                  "camera": {"eye": [0, 0, eye], "corner": [-128 * s, -96 * s, eye + 1], "right": [s, 0, 0],
                             "up": [0, s, 0], "width": 256, "height": 192}}))
PY
  "$graze" render "$out/elephant-$e.json" --png "$out/img" --routines 'mesh/bvh-*' --json "$out/elephant$e.json" >/dev/null
done
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
runs = [("`symmetric-sphere`", "symmetric"), ("elephant, eye 2 away", "elephant1"), ("eye 2^10 away", "elephant10"),
        ("eye 2^16 away", "elephant16")]
data = {k: json.load(open(f"{d}/{k}.json")) for _, k in runs}
print("| routine | " + " | ".join(f"{t} ({data[k]['width']} × {data[k]['height']} pixels)" for t, k in runs) + " |")
print("|---|" + "---|" * len(runs))
for i, r in enumerate(data["symmetric"]["routines"]):
    cells = []
    for _, k in runs:
        p = data[k]["routines"][i]["pixels"]
        cells.append(f"**{p['traversal_miss']}** / {p['false_miss']}")
    print(f"| `{r['routine']}` | " + " | ".join(cells) + " |")
PY

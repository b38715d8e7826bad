#!/bin/sh
# docs/measure/mesh-oracle-scale.sh — the mesh oracle's cost against the
# size of a real model (docs/performance.md, "Real meshes"): CGAL's elephant
# (5 558 triangles), armadillo, bunny00 and refined_elephant (88 928) from
# Debian's libcgal-demo, and refined_elephant split twice into four
# (each triangle at its edges' midpoints, rounded to double: 1 422 848
# triangles), made here into BUILD/meshes. Prints the exact oracle's time per
# ray (graze_bench, its index built before the loop), then the campaign's
# time for COUNT and 5 × COUNT rays with Embree's robust scene (one routine,
# one thread; the summaries' `seconds`, the twin's index among them): the
# campaign's cost per ray past its fixed cost is their difference over
# 4 × COUNT.
# Usage: docs/measure/mesh-oracle-scale.sh [BUILD] [COUNT]
set -eu
default_count=1000
. "$(dirname "$0")/common.sh"
meshes="$build/meshes"
mkdir -p "$meshes"
for m in elephant armadillo bunny00 refined_elephant; do
  [ -s "$meshes/$m.off" ] || tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -O "data/meshes/$m.off" > "$meshes/$m.off"
done
if [ ! -s "$meshes/refined_elephant-x16.off" ]; then
  /usr/bin/python3 - "$meshes/refined_elephant.off" "$meshes/refined_elephant-x16.off" <<'PY'
import sys
tok = open(sys.argv[1]).read().split()
assert tok[0] == "OFF"
nv, nf = int(tok[1]), int(tok[2])
p = 4
vs = []
for i in range(nv):
    vs.append(tuple(float(x) for x in tok[p:p + 3])); p += 3
fs = []
for i in range(nf):
    k = int(tok[p]); f = [int(x) for x in tok[p + 1:p + 1 + k]]; p += 1 + k
    fs += [(f[0], f[j], f[j + 1]) for j in range(1, k - 1)]
for level in range(2):
    mid = {}
    def m(a, b):
        key = (min(a, b), max(a, b))
        if key not in mid:
            va, vb = vs[a], vs[b]
            vs.append(tuple((x + y) / 2 for x, y in zip(va, vb)))
            mid[key] = len(vs) - 1
        return mid[key]
    nxt = []
    for a, b, c in fs:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        nxt += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    fs = nxt
with open(sys.argv[2], "w") as out:
    out.write("OFF\n%d %d 0\n" % (len(vs), len(fs)))
    out.write("".join("%r %r %r\n" % v for v in vs))
    out.write("".join("3 %d %d %d\n" % f for f in fs))
PY
fi
echo "## the exact oracle per ray (graze_bench)"
GRAZE_BENCH_MESHES="$meshes" "$build/bin/graze_bench" --benchmark_filter='mesh_file_oracle' --benchmark_min_time=1 2>&1 |
  grep -E '^(Benchmark|mesh_file_oracle|-)'
echo
echo "## a campaign with Embree's robust scene, one thread"
plugin="$build/plugins/embree.so"
if [ ! -e "$plugin" ]; then
  echo "(no $plugin: skipped)"
  exit 0
fi
echo "| model | triangles | $count rays | $((5 * count)) rays | per ray past the fixed cost |"
echo "|---|---|---|---|---|"
seconds() { /usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["seconds"])' "$1"; }
for m in elephant armadillo bunny00 refined_elephant refined_elephant-x16; do
  for n in "$count" "$((5 * count))"; do
    (cd "$meshes" && "$graze" run --plugin "$plugin" --routines 'mesh/embree.robust-avx2' --generator "mesh/file:$m.off" \
      --count "$n" --seed 1 --threads 1 --json "$out/$n.json" --quiet >/dev/null 2>&1)
  done
  t1=$(seconds "$out/$count.json") t5=$(seconds "$out/$((5 * count)).json")
  tris=$(awk 'NR == 2 {print $2; exit}' "$meshes/$m.off")
  /usr/bin/python3 -c 'import sys; m, tris, t1, t5, c = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]); print("| %s | %s | %.2f s | %.2f s | %.1f µs |" % (m, tris, t1, t5, (t5 - t1) / (4 * c) * 1e6))' \
    "$m" "$tris" "$t1" "$t5" "$count"
done

#!/bin/sh
# docs/measure/pip-cost.sh — the cost of a point against a coastline's size
# of ring (docs/concepts.md, "The inside test alone"): every point-in-polygon
# routine, and the library plugins of BUILD and plugins/js that have some, on
# COUNT points of point-in-polygon/coastline (the Koch snowflake of level 8,
# 196 608 vertices), one thread: each routine's time per point (a built-in's
# over a sample of each chunk, a plugin's as its worker timed its calls: the
# median over chunks), its misclassified of its strict points; and the
# exact oracle's time per point alone (graze classify of the same points,
# the ring made and checked once before: its time is taken off).
# Usage: docs/measure/pip-cost.sh [BUILD] [COUNT]
set -eu
default_count=1000
. "$(dirname "$0")/common.sh"
set --
for p in cgal boost geos; do [ -e "$build/plugins/$p.so" ] && set -- "$@" --plugin "$build/plugins/$p.so"; done
js="$(dirname "$0")/../../plugins/js"
if command -v node >/dev/null && [ -d "$js/node_modules/point-in-polygon" ]; then
  for p in pip turf d3-polygon robust-pip; do set -- "$@" --plugin "$js/$p.mjs"; done
fi
"$graze" run "$@" --generator point-in-polygon/coastline --routines 'point-in-polygon/*' --count "$count" --seed 1 \
  --threads 1 --chunk 250 --json "$out/coast.json" --quiet
python3 - "$out/coast.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
timing = s["timing"]["routines"]
print("| routine | time per point | misclassified of strict |")
print("|---|---|---|")
for r in s["routines"]:
    t = timing.get(r["routine"], {}).get("ns_per_case")
    cell = "—" if t is None else (f"{t / 1e3:.1f} µs" if t < 1e6 else f"{t / 1e6:.2f} ms")
    bad = r["misclassified"]
    print(f"| `{r['routine']}` | {cell} | {'**' + str(bad) + '**' if bad else bad} of {r['strict']} |")
PY
"$graze" cases point-in-polygon/coastline --count "$count" --seed 1 > "$out/points.jsonl"
head -n 1 "$out/points.jsonl" > "$out/one.jsonl"
python3 - "$graze" "$out" "$count" <<'PY'
import subprocess, sys, time
graze, out, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
def took(f):
    t = time.perf_counter()
    subprocess.run([graze, "classify", f"{out}/{f}"], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t
one, all_ = took("one.jsonl"), took("points.jsonl")
print(f"\nThe exact oracle (graze classify, f64): {(all_ - one) / (n - 1) * 1e3:.2f} ms a point "
      f"(the ring made and checked once: {one:.2f} s).")
PY

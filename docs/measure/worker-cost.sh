#!/bin/sh
# docs/measure/worker-cost.sh — what a worker costs a case (docs/protocol.md):
# the same textbook sphere test built in, in a C plugin (graze's worker), in
# JavaScript and in Python, on sphere/uniform at two counts, wall time, the
# median of 3 each. The difference between the counts is the cost of the
# cases alone (the workers' start, Node's and Python's, is paid once). The
# last column is the routine's own time a case as the run's summary gives it
# (`timing`: a built-in timed by graze, a plugin's by its worker, call by
# call), from one more run of 1 000 000 cases.
# The numpy routine runs under GRAZE_PYTHON, or Debian's /usr/bin/python3
# (bootstrap installs python3-numpy for it).
# Usage: docs/measure/worker-cost.sh [BUILD]
set -eu
build=${1:-build}
export GRAZE_PYTHON=${GRAZE_PYTHON:-/usr/bin/python3}
graze="$build/bin/graze"
median() { sort -n | sed -n 2p; }
wall() {  # plugin (or ""), routine, count
  for i in 1 2 3; do
    /usr/bin/time -f %e "$graze" run ${1:+--plugin "$1"} --routines "$2" --generator sphere/uniform --count "$3" \
      --seed 4 --quiet --json /dev/null 2>&1 >/dev/null | tail -1
  done | median
}
own() {  # plugin (or ""), routine: its ns_per_case in a run's timing
  j=$(mktemp)
  "$graze" run ${1:+--plugin "$1"} --routines "$2" --generator sphere/uniform --count 1000000 --seed 4 --quiet --json "$j" 2>/dev/null
  python3 -c "import json,sys; print(f'{json.load(open(sys.argv[1]))[\"timing\"][\"routines\"][sys.argv[2]][\"ns_per_case\"]:.0f} ns')" "$j" "$2"
  rm -f "$j"
}
echo "| routine | 200 000 cases | 1 000 000 cases | per case beyond the built-in (the 800 000 between) | the routine's own time a case |"
echo "|---|---|---|---|---|"
b2=$(wall "" sphere/textbook/f64 200000)
b10=$(wall "" sphere/textbook/f64 1000000)
echo "| \`sphere/textbook/f64\` (built in) | $b2 s | $b10 s | — | $(own "" sphere/textbook/f64) |"
for spec in "$build/tests/plugin_example_c.so|sphere/example_c.textbook/f64|C plugin, graze's worker" \
            "tests/workers/faulty.mjs|sphere/faultyjs.textbook/f64|JavaScript" \
            "tests/workers/faulty.py|sphere/faultypy.textbook/f64|Python" \
            "tests/workers/numpy_sphere.py|sphere/numpy.textbook/f64|Python, numpy over each batch"; do
  p=${spec%%|*}
  rest=${spec#*|}
  r=${rest%%|*}
  what=${rest#*|}
  t2=$(wall "$p" "$r" 200000)
  t10=$(wall "$p" "$r" 1000000)
  per=$(python3 -c "print(f'{(($t10 - $t2) - ($b10 - $b2)) / 800000 * 1e6:.2f} µs')")
  echo "| \`$r\` ($what) | $t2 s | $t10 s | $per | $(own "$p" "$r") |"
done

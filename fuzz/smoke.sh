#!/usr/bin/env bash
# fuzz/smoke.sh BUILD SECONDS — build the harnesses with clang (fuzz/build.sh)
# and run each under libFuzzer for SECONDS from a copy of its seed corpus.
# A property violation is a crash: libFuzzer exits non-zero and so does this.
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$SRC/build/fuzz-clang}
SECONDS_EACH=${2:-10}
"$SRC/fuzz/build.sh" "$BUILD"
for src in "$SRC"/fuzz/fuzz_*.cpp; do
  f=$(basename "$src" .cpp)
  f=${f#fuzz_}
  work=$(mktemp -d)
  cp "$SRC/fuzz/corpus/$f"/* "$work/"
  dict=()
  [ -f "$SRC/fuzz/$f.dict" ] && dict=(-dict="$SRC/fuzz/$f.dict")
  echo "== fuzz_$f, ${SECONDS_EACH} s"
  status=0
  ASAN_OPTIONS=detect_leaks=0 "$BUILD/out/fuzz_$f" -max_total_time="$SECONDS_EACH" -print_final_stats=1 \
    -artifact_prefix="$BUILD/crash-$f-" "${dict[@]}" "$work" > "$BUILD/fuzz_$f.log" 2>&1 || status=$?
  grep -E "stat::number_of_executed_units|stat::new_units_added|ERROR|violated|Done" "$BUILD/fuzz_$f.log" || true
  rm -rf "$work"
  if [ "$status" -ne 0 ]; then
    echo "fuzz/smoke.sh: fuzz_$f failed (exit $status); the input is in $BUILD/crash-$f-*" >&2
    exit 1
  fi
done
echo "fuzz/smoke.sh: every harness ran ${SECONDS_EACH} s without a property violation"

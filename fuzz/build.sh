#!/usr/bin/env bash
# fuzz/build.sh — build the libFuzzer harnesses, OSS-Fuzz style.
#
# Honours $CXX, $CXXFLAGS, $LIB_FUZZING_ENGINE and $OUT as OSS-Fuzz sets
# them; alone, it uses clang++ with libFuzzer and AddressSanitizer and
# writes to build/fuzz-clang/out. Each harness gets its seed corpus
# (<name>_seed_corpus.zip when zip exists, else a folder) and, where it helps,
# a dictionary (<name>.dict).
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$SRC/build/fuzz-clang}
mkdir -p "$BUILD" && BUILD=$(cd "$BUILD" && pwd)
export CXX=${CXX:-clang++}
export CXXFLAGS=${CXXFLAGS:--O1 -g -fsanitize=address,fuzzer-no-link}
OUT=${OUT:-$BUILD/out}
mkdir -p "$BUILD" "$OUT"
cmake -S "$SRC" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$CXX" \
  -DCMAKE_CXX_FLAGS="$CXXFLAGS" -DGRAZE_FUZZ=ON -DGRAZE_BUILD_TESTS=OFF -DGRAZE_BUILD_BENCH=OFF > "$BUILD/configure.log"
# Every harness fuzz/fuzz_<name>.cpp (CMakeLists.txt finds them the same way).
fuzzers=()
for src in "$SRC"/fuzz/fuzz_*.cpp; do n=$(basename "$src" .cpp); fuzzers+=("${n#fuzz_}"); done
cmake --build "$BUILD" -j"${GRAZE_JOBS:-2}" --target "${fuzzers[@]/#/fuzz_}" > "$BUILD/build.log"
for f in "${fuzzers[@]}"; do
  cp "$BUILD/bin/fuzz_$f" "$OUT/"
  if command -v zip > /dev/null; then
    (cd "$SRC/fuzz/corpus/$f" && zip -q -r "$OUT/fuzz_${f}_seed_corpus.zip" .)
  else
    rm -rf "$OUT/fuzz_${f}_seed_corpus" && cp -r "$SRC/fuzz/corpus/$f" "$OUT/fuzz_${f}_seed_corpus"
  fi
  [ -f "$SRC/fuzz/$f.dict" ] && cp "$SRC/fuzz/$f.dict" "$OUT/fuzz_$f.dict"
done
echo "fuzz/build.sh: harnesses in $OUT"

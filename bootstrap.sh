#!/usr/bin/env bash
# bootstrap.sh — set graze up on a fresh Debian 12 machine and run it.
#
#   ./bootstrap.sh audit   install what is missing, build, run the flagship audit
#   ./bootstrap.sh test    install what is missing, build, run the whole test suite
#
# Installing needs root (apt-get); run as root, or with sudo available.
set -euo pipefail

cd "$(dirname "$0")"
ROOT=$(pwd)
BUILD=${GRAZE_BUILD_DIR:-$ROOT/build}
JOBS=${GRAZE_JOBS:-2}

PACKAGES=(
  g++ cmake make pkg-config ccache
  libcgal-dev libgmp-dev libmpfr-dev libglm-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev googletest libbenchmark-dev
  clang libclang-rt-14-dev zip libsqlite3-dev gnuplot-nox chromium libpng-dev
  # Python 3: workers in Python (workers/python, docs/protocol.md) and their tests;
  # numpy for its batch routines (graze_worker.batch); pip and setuptools for
  # the test that installs workers/python as a package.
  python3 python3-numpy python3-pip python3-setuptools
  # mimalloc, the campaigns' allocator (CMakeLists.txt: GMP allocates per operation).
  libmimalloc-dev
  # The libraries audited by plugins/ (each plugin is built when its package is there).
  libembree-dev libbullet-dev libode-dev libopenscenegraph-dev libboost-dev libgeos-dev libvtk9-dev libopen3d-dev
  # CGAL's demo data: the audit's real mesh (data/meshes/elephant.off) comes from it.
  libcgal-demo
  # A single-node Slurm for the suite's cluster test (tests/slurm/cluster.sh, deploy/slurm/).
  slurmctld slurmd slurm-client munge
)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "bootstrap: all packages present"
    return
  fi
  echo "bootstrap: installing ${missing[*]}"
  local SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "bootstrap: need root to apt-get install ${missing[*]}" >&2; exit 1; }
    SUDO=sudo
  fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The JavaScript libraries audited through the worker protocol (plugins/js:
# three.js, two versions pinned in package-lock.json), with Node: the
# machine's, or Debian's.
install_js() {
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    local SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO=sudo
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
  fi
  # Installed again when the lock file names packages node_modules lacks
  # (npm records what it installed in node_modules/.package-lock.json).
  local want="$ROOT/plugins/js/package-lock.json" have="$ROOT/plugins/js/node_modules/.package-lock.json"
  if [ ! -f "$have" ] || ! python3 - "$want" "$have" <<'PY'
import json, sys
want, have = (json.load(open(p)).get("packages", {}) for p in sys.argv[1:])
sys.exit(0 if all(have.get(k, {}).get("version") == v.get("version") for k, v in want.items() if k) else 1)
PY
  then
    (cd "$ROOT/plugins/js" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

build() {
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$BUILD" -j"$JOBS"
}

audit() {
  # The flagship audit: every built-in routine of every family on the
  # standard generators, one campaign file, one HTML report.
  local out
  out=$(realpath -m "${GRAZE_AUDIT_DIR:-$ROOT/audit}")
  local count=${GRAZE_AUDIT_COUNT:-100000}
  mkdir -p "$out"
  rm -f "$out/campaign.db" "$out/campaign.db-wal" "$out/campaign.db-shm"
  # What the figures were measured with (commit, machine, compiler, library
  # versions): docs/measure/library-results.py heads its page with it.
  python3 "$ROOT/docs/measure/provenance.py" "$ROOT" "$BUILD" count="$count" \
    implicit_count="${GRAZE_AUDIT_IMPLICIT_COUNT:-20000}" scene_count="${GRAZE_AUDIT_SCENE_COUNT:-20000}" \
    transform_count="${GRAZE_AUDIT_TRANSFORM_COUNT:-10000}" mesh_count="${GRAZE_AUDIT_MESH_COUNT:-10000}" \
    coastline_count="${GRAZE_AUDIT_COASTLINE_COUNT:-1000}" \
    > "$out/provenance.json" || echo "bootstrap: could not write $out/provenance.json (the audit goes on)" >&2
  # Every library plugin that was built (plugins/), beside the built-in routines.
  local plugins=()
  for p in "$BUILD"/plugins/*.so; do [ -e "$p" ] && plugins+=(--plugin "$p"); done
  # JavaScript libraries (plugins/js, run by Node through the worker protocol).
  # (every adapter in plugins/js, once `npm ci` has installed their packages;
  # plugins/js/lib holds their shared helpers, which are not workers).
  if [ -d "$ROOT/plugins/js/node_modules" ] && command -v node >/dev/null; then
    for p in "$ROOT"/plugins/js/*.mjs; do plugins+=(--plugin "$p"); done
  fi
  local gens
  gens=$("$BUILD/bin/graze" list | awk '/^generators:/{g=1; next} /^transformed/{g=0} g && NF && $1 !~ /@/ {print $1}')
  for g in $gens; do
    local f=${g//\//-} n=$count chunk=20000
    # Implicit surfaces: 36 root-finder routines, some of thousands of steps, and an
    # oracle of ~0.1-0.3 ms a case: fewer cases (in chunks that keep both
    # cores busy), as for the elephant.
    if [ "${g%%/*}" = implicit ]; then n=${GRAZE_AUDIT_IMPLICIT_COUNT:-20000}; chunk=5000; fi
    # Scenes: every object's oracle and every kit's routines per case (tori,
    # tessellated spheres among them): fewer cases, as for implicit surfaces.
    # Spawned rays likewise (two scene queries per case and routine).
    case "${g%%/*}" in scene | spawn) n=${GRAZE_AUDIT_SCENE_COUNT:-20000}; chunk=5000 ;; esac
    # The coastline: every routine walks its 196 608 edges a point (a few
    # hundred microseconds to milliseconds each): a thousand points.
    if [ "$g" = point-in-polygon/coastline ]; then n=${GRAZE_AUDIT_COASTLINE_COUNT:-1000}; chunk=250; fi
    echo
    "$BUILD/bin/graze" run "${plugins[@]}" --routines "${g%%/*}/*" --generator "$g" --count "$n" --seed 1 \
      --db "$out/campaign.db" --chunk "$chunk" --json "$out/$f.json"
  done
  # Modelling transforms: one generator per ray family under a transform
  # kind (each sweeps it: scale, translation, condition number, ...), every
  # routine of the family under every strategy (src/families/strategies.hpp),
  # so that the report sets model space beside world space.
  local transformed
  transformed=$("$BUILD/bin/graze" list | awk '/^transformed generators/{g=1; next} /^scenes/{g=0} g && NF {print $1}')
  for g in $transformed; do
    local fam=${g%%/*} f=${g//\//-}
    echo
    "$BUILD/bin/graze" run --routines "$fam/*,$fam/*@*" --generator "$g" --count "${GRAZE_AUDIT_TRANSFORM_COUNT:-10000}" \
      --seed 1 --db "$out/campaign.db" --chunk 5000 --json "$out/${f//@/-at-}.json"
  done
  # A real modelled mesh (CGAL's elephant, 5 558 triangles, from Debian's
  # libcgal-demo): fewer cases, as each costs every routine 5 558 triangles.
  # Run (and reported) from its folder, so that the generator is named
  # mesh/file:elephant.off wherever the build is.
  mkdir -p "$BUILD/meshes"
  [ -s "$BUILD/meshes/elephant.off" ] ||
    tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -O data/meshes/elephant.off > "$BUILD/meshes/elephant.off"
  echo
  (cd "$BUILD/meshes" && "$BUILD/bin/graze" run "${plugins[@]}" --routines "mesh/*" --generator mesh/file:elephant.off \
    --count "${GRAZE_AUDIT_MESH_COUNT:-10000}" --seed 1 --db "$out/campaign.db" --chunk 5000 \
    --json "$out/mesh-file-elephant.json")
  # Larger models from the same data (52 000 to 88 928 triangles): the
  # oracle's index makes its cost per ray nearly flat in the triangles, but
  # the built-in routines and several libraries' loops go over every
  # triangle of every case (Rapier's adapter 40-63 ms a ray on these), so a
  # few hundred rays each.
  for m in armadillo bunny00 refined_elephant; do
    [ -s "$BUILD/meshes/$m.off" ] ||
      tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -O "data/meshes/$m.off" > "$BUILD/meshes/$m.off"
    echo
    (cd "$BUILD/meshes" && "$BUILD/bin/graze" run "${plugins[@]}" --routines "mesh/*" --generator "mesh/file:$m.off" \
      --count "${GRAZE_AUDIT_BIG_MESH_COUNT:-300}" --seed 1 --db "$out/campaign.db" --chunk 150 \
      --json "$out/mesh-file-$m.json")
  done
  # Error images: every built-in scene at the origin and 2^20 from it, the
  # naive and the robust kit in f32 and f64 (graze render), for the report.
  rm -rf "$out/images"
  mkdir -p "$out/images"
  local scenes
  scenes=$("$BUILD/bin/graze" list | awk '/^scenes/{s=1; next} s && NF {print $1}')
  # The symmetric sphere at the origin also by every BVH routine: the holes
  # its box tests leave in the traversal (Ize's figure), drawn apart.
  for s in $scenes; do
    for scale in "" 20; do
      local bvh=
      [ "$s" = symmetric-sphere ] && [ -z "$scale" ] && bvh=',mesh/bvh-*'
      echo
      "$BUILD/bin/graze" render "builtin:$s" ${scale:+--scale "$scale"} --png "$out/images" \
        --routines "scene/naive/f32,scene/robust/f32,scene/naive/f64,scene/robust/f64$bvh" \
        --json "$out/images/$s${scale:+-2^$scale}.json"
    done
  done
  # ULP maps (graze ulpmap): each point-in-polygon, polygon and mesh routine's
  # first misclassification, its inputs over the 64 x 64 grid of adjacent
  # numbers around it (Kettner et al.'s figure), for the report.
  echo
  (cd "$BUILD/meshes" && "$BUILD/bin/graze" ulpmap "${plugins[@]}" --db "$out/campaign.db" \
    --routines 'point-in-polygon/*,polygon/*,mesh/*' --size 64 --png "$out/images" --json "$out/images/ulpmaps.json")
  # Each failure mode's reproducer, shrunk into the store (the report only reads them).
  echo
  # (Built-in routines only, as before: a plugin's modes are shown as found.)
  (cd "$BUILD/meshes" && "$BUILD/bin/graze" shrink --db "$out/campaign.db")
  (cd "$BUILD/meshes" && "$BUILD/bin/graze" report "$out/campaign.db" --html "$out/report.html" --md "$out/report.md" \
    --json "$out/report.json" --render "$out/images")
  echo
  echo "bootstrap: audit written to $out/report.html (also report.md, report.json, campaign.db, one JSON summary per generator, images/, provenance.json)"
}

# The whole suite again, built with AddressSanitizer and UBSan in a build
# folder of its own (GRAZE_SANITIZE; no benchmarks; the libFuzzer smoke run
# is the plain build's, already under ASan; the Slurm test is the plain
# build's too: it tests the scheduler scripts, and the graze commands its jobs
# run are the ones the sanitized suite runs anyway). Audited code crashes on purpose
# in the plugin tests: ASan leaves fatal signals to graze's own handlers.
# GRAZE_SANITIZE=0 skips it.
sanitized() {
  [ "${GRAZE_SANITIZE:-1}" = 0 ] && return
  local dir=${GRAZE_SANITIZE_DIR:-$BUILD-asan}
  export ASAN_OPTIONS=${ASAN_OPTIONS:-handle_segv=0:handle_sigbus=0:handle_sigfpe=0:handle_sigill=0:handle_abort=0:allow_user_segv_handler=1:detect_leaks=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DGRAZE_SANITIZE=ON -DGRAZE_BUILD_BENCH=OFF
  cmake --build "$dir" -j"$JOBS"
  ctest --test-dir "$dir" --output-on-failure --no-tests=error -j"$JOBS" -E '^Slurm\.'
}

case "${1:-}" in
  audit) install_missing; install_js; build; audit ;;
  test)
    install_missing
    install_js
    build
    ctest --test-dir "$BUILD" --output-on-failure --no-tests=error -j"$JOBS"
    sanitized
    ;;
  *) echo "usage: $0 audit|test" >&2; exit 2 ;;
esac

#!/bin/sh
# tests/workers/packages.sh — the worker packages as a user installs them:
# workers/js into a scratch project with npm (offline: a local folder), and
# workers/python with pip into a scratch folder (from a copy, so that the
# build leaves nothing in the repository); then the example in each
# package's README (its first ```js or ```python block, as printed) run by
# graze beside the built-in textbook test. Fails if a step fails, if the
# example's routine is not in the summary, or if it crashed.
# Usage: packages.sh GRAZE ROOT   (GRAZE_PYTHON: a Python 3 with numpy and pip)
set -eu
graze=$1 root=$2
py=${GRAZE_PYTHON:-/usr/bin/python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
block() {  # README, language: the first fenced block of that language
  awk -v lang="$2" '$0 == "```" lang {on = 1; next} on && $0 == "```" {exit} on {print}' "$1"
}
check() {  # summary, routine
  "$py" - "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r = [x for x in s["routines"] if x["routine"] == sys.argv[2]]
assert r, "no %s in the summary: %s" % (sys.argv[2], [x["routine"] for x in s["routines"]])
assert r[0]["crashes"] == 0 and r[0]["timeouts"] == 0, r[0]
assert r[0]["strict"] > 0, r[0]
print("packages.sh: %s judged on %d cases, %d misclassified" % (sys.argv[2], r[0]["strict"], r[0]["misclassified"]))
PY
}

if command -v node >/dev/null && command -v npm >/dev/null; then
  mkdir "$tmp/js"
  (cd "$tmp/js" && npm install --offline --no-audit --no-fund --loglevel=error "$root/workers/js" >/dev/null)
  block "$root/workers/js/README.md" js > "$tmp/js/mine.mjs"
  (cd "$tmp/js" && env -u GRAZE_WORKER_JS "$graze" run --plugin mine.mjs --routines 'sphere/mine.*,sphere/textbook/f64' \
     --generator sphere/uniform --count 3000 --quiet --json s.json)
  check "$tmp/js/s.json" sphere/mine.textbook/f64
else
  echo "packages.sh: no node and npm: the JavaScript package is not checked" >&2
  exit 1
fi

cp -r "$root/workers/python" "$tmp/pysrc"
"$py" -m pip install --quiet --no-deps --no-build-isolation --no-index --target "$tmp/site" "$tmp/pysrc" 2>/dev/null
mkdir "$tmp/py"
block "$root/workers/python/README.md" python > "$tmp/py/mine.py"
# The installed package, not graze's own copy: PYTHONPATH is graze's to set, so
# the example runs from the site folder's parent with the package beside it.
cp "$tmp/site/graze_worker.py" "$tmp/py/graze_worker.py"
test -d "$tmp/site/graze_worker-1.1.0.dist-info"
(cd "$tmp/py" && GRAZE_PYTHON="$py" "$graze" run --plugin mine.py --routines 'sphere/mine.*,sphere/textbook/f64' \
   --generator sphere/uniform --count 3000 --quiet --json s.json)
check "$tmp/py/s.json" sphere/mine.textbook-np/f64

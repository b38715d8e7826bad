#!/bin/sh
# tests/layers/check_includes.sh — the layering the build enforces, checked
# on the includes too (a header-only use links): each folder may include
# only its own files and those of the layers below it.
#   num/                      the number formats (shared by exact/ and float/)
#   exact/   float/           the oracle; the routines under test
#   src/                      cases, families, registry, one case evaluated
#   gen/                      generation: generators, transforms, search
#   campaign/                 runs, figures, store        host/  plugin host
#   reports/                  reports (never the generation layer)
#   cli/  fuzz/  tests/       the tools on top
# Usage: tests/layers/check_includes.sh SOURCE_DIR
set -eu
cd "${1:-.}"
status=0
check() {  # folder, the folders it may include (besides the standard and third-party headers)
  dir=$1
  shift
  allowed="$*"
  for f in $(find "$dir" -name '*.cpp' -o -name '*.hpp' -o -name '*.h' | sort); do
    grep -n '^#include "' "$f" | while IFS= read -r line; do
      inc=$(printf '%s\n' "$line" | sed 's/^[0-9]*:#include "\([^"]*\)".*/\1/')
      top=${inc%%/*}
      ok=0
      for a in $allowed; do [ "$top" = "$a" ] && ok=1; done
      if [ $ok = 0 ]; then
        printf '%s:%s: %s may not include %s (allowed: %s)\n' "$f" "${line%%:*}" "$dir/" "$inc" "$allowed"
        echo x >> "$tmp"
      fi
    done
  done
}
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
check num num
check exact exact num
check float float num
check src src exact float num graze
check gen gen src exact float num graze
check campaign campaign gen src exact float num graze
check host host src exact float num graze
check reports reports campaign src exact float num graze
[ -s "$tmp" ] && status=1
[ $status = 0 ] && echo "layers: every include goes down"
exit $status

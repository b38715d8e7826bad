#!/usr/bin/env bash
# tests/docs/run_docs.sh GRAZE FILE... — runs every command of the fenced
# ```sh blocks that a <!-- runnable --> line marks in the given Markdown
# files, with `build/bin/graze` (or a leading `graze`) as GRAZE, each in a
# scratch folder; fails naming the file, line and command of the first that
# exits non-zero. So the commands the docs show cannot drift from graze.
set -uo pipefail
GRAZE=$1
shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
count=0
for file in "$@"; do
  n=0
  marked=0
  inblock=0
  while IFS= read -r line || [ -n "$line" ]; do
    n=$((n + 1))
    if [ "$inblock" = 1 ]; then
      if [[ $line == '```'* ]]; then inblock=0; marked=0; continue; fi
      [[ -z ${line// /} || $line == '#'* ]] && continue
      cmd=${line//build\/bin\/graze/\"$GRAZE\"}
      [[ $cmd == graze\ * ]] && cmd="\"$GRAZE\" ${cmd#graze }"
      count=$((count + 1))
      if ! (cd "$work" && eval "$cmd") > "$work/out" 2>&1; then
        echo "run_docs: $file:$n: failed: $line" >&2
        tail -5 "$work/out" >&2
        status=1
      fi
      continue
    fi
    if [[ $line == '<!-- runnable -->' ]]; then marked=1; continue; fi
    if [[ $marked == 1 && $line == '```sh'* ]]; then inblock=1; continue; fi
    [[ -n ${line// /} ]] && marked=0
  done < "$file"
done
[ "$count" -gt 0 ] || { echo "run_docs: no runnable command found" >&2; exit 1; }
echo "run_docs: $count commands ran"
exit $status

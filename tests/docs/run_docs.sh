#!/usr/bin/env bash
# tests/docs/run_docs.sh GRAZE FILE... — runs the commands the docs show, so
# that they cannot drift from graze; fails naming the file, line and command
# of each that does not exit as shown. Two kinds of fenced block, each marked
# by the line before it:
#   <!-- runnable -->    a ```sh block: every line a command, each expected
#                        to exit 0, each in the scratch folder;
#   <!-- transcript -->  a session as printed: "$ " lines are commands ("\"
#                        at a line's end and "> " lines continue one), the
#                        lines after a command its output. `$ cat F` of a
#                        file not yet there writes the shown lines into F
#                        (the session's input); `$ echo $?` states the exit
#                        status of the command before it (else 0 is
#                        expected); "…" elides output.
# `graze` runs GRAZE, and `build/…` paths (build/bin/graze too) reach GRAZE's
# build folder.
set -uo pipefail
GRAZE=$1
shift
build=$(cd "$(dirname "$GRAZE")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ln -s "$build" "$work/build"
status=0
count=0

# `graze` in a command is GRAZE: a function, so that it is the same wherever
# it stands (a loop's body, after a pipe), and `build/` is GRAZE's build.
graze() { "$GRAZE" "$@"; }

run_one() {  # FILE LINE COMMAND EXPECTED-STATUS
  count=$((count + 1))
  (cd "$work" && eval "$3") > "$work/.out" 2>&1
  local got=$?
  if [ "$got" != "$4" ]; then
    echo "run_docs: $1:$2: exit $got, expected $4: $3" >&2
    tail -5 "$work/.out" >&2
    status=1
  fi
}

for file in "$@"; do
  n=0
  mode=""     # "", runnable, transcript: the next fenced block's kind
  inblock=""  # the kind of the block being read
  pending=""  # transcript: the command read, not yet run
  pending_line=0
  cont=0      # transcript: the command continues on the next line
  cat_file="" # transcript: `$ cat F` of a missing F: its lines
  cat_lines=()
  flush() {
    if [ -n "$cat_file" ]; then
      printf '%s\n' "${cat_lines[@]}" > "$work/$cat_file"
      cat_file=""
      cat_lines=()
    fi
    if [ -n "$pending" ]; then run_one "$file" "$pending_line" "$pending" "${1:-0}"; fi
    pending=""
  }
  while IFS= read -r line || [ -n "$line" ]; do
    n=$((n + 1))
    if [ "$inblock" = runnable ]; then
      if [[ $line == '```'* ]]; then inblock=""; continue; fi
      [[ -z ${line// /} || $line == '#'* ]] && continue
      run_one "$file" "$n" "$line" 0
      continue
    fi
    if [ "$inblock" = transcript ]; then
      if [[ $line == '```'* ]]; then flush 0; inblock=""; continue; fi
      if [ "$cont" = 1 ] || [[ -n $pending && $line == '> '* ]]; then
        [[ $line == '> '* ]] && line=${line#> }
        pending+=$'\n'"$line"
        [[ $line == *'\' ]] && cont=1 || cont=0
        continue
      fi
      if [[ $line == '$ echo $?' ]]; then
        IFS= read -r line || true
        n=$((n + 1))
        flush "$line"
        continue
      fi
      if [[ $line == '$ '* ]]; then
        flush 0
        local_cmd=${line#\$ }
        if [[ $local_cmd =~ ^cat\ ([A-Za-z0-9._-]+)$ && ! -e "$work/${BASH_REMATCH[1]}" ]]; then
          cat_file=${BASH_REMATCH[1]}
          continue
        fi
        pending=$local_cmd
        pending_line=$n
        [[ $line == *'\' ]] && cont=1 || cont=0
        continue
      fi
      [ -n "$cat_file" ] && [[ $line != '…' ]] && cat_lines+=("$line")
      continue
    fi
    if [[ $line == '<!-- runnable -->' ]]; then mode=runnable; continue; fi
    if [[ $line == '<!-- transcript -->' ]]; then mode=transcript; continue; fi
    if [[ -n $mode && $line == '```'* ]]; then inblock=$mode; mode=""; continue; fi
    [[ -n ${line// /} ]] && mode=""
  done < "$file"
done
[ "$count" -gt 0 ] || { echo "run_docs: no command found" >&2; exit 1; }
echo "run_docs: $count commands ran"
exit $status

# docs/measure/common.sh — sourced by the scripts here after they set
# default_count: BUILD and COUNT from their arguments (an absolute build
# folder: a script may run graze from another folder), graze, and a scratch
# folder $out removed on exit.
build=$(cd "${1:-build}" && pwd)
count=${2:-$default_count}
graze="$build/bin/graze"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

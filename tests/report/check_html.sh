#!/usr/bin/env bash
# tests/report/check_html.sh GRAZE CHROMIUM — a small campaign's HTML report
# opened in headless Chromium: the page must load (the DOM is dumped after
# it has run) with its title, its table of contents, the "At a glance"
# summary, its tables and its plots (accuracy against cost, the small
# multiples, the cancellation).
# Also leaves a screenshot next to it (report.png) for a person to look at.
set -euo pipefail
GRAZE=$1
CHROMIUM=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$GRAZE" run --routines 'sphere/textbook/f32,sphere/geometric-stable/f32' --generator sphere/grazing --count 3000 \
  --db "$dir/c.db" --quiet 2> /dev/null
"$GRAZE" report "$dir/c.db" --html "$dir/report.html" 2> /dev/null
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --user-data-dir="$dir/profile")
timeout 120 "$CHROMIUM" "${flags[@]}" --dump-dom "file://$dir/report.html" > "$dir/dom.html" 2> "$dir/chromium.log"
svgs=$(grep -o "<svg" "$dir/dom.html" | wc -l)
grep -q "<title>graze report</title>" "$dir/dom.html" || { echo "no title in the loaded page"; exit 1; }
grep -q "sphere/textbook/f32" "$dir/dom.html" || { echo "no routine table in the loaded page"; exit 1; }
grep -q "<nav><b>Contents</b>" "$dir/dom.html" || { echo "no table of contents in the loaded page"; exit 1; }
grep -q "<h2 id=\"glance\">At a glance</h2>" "$dir/dom.html" || { echo "no 'At a glance' summary in the loaded page"; exit 1; }
grep -q "accuracy against cost" "$dir/dom.html" || { echo "no accuracy-against-cost plot in the loaded page"; exit 1; }
grep -q "misclassified fraction, per variant" "$dir/dom.html" || { echo "no small multiples in the loaded page"; exit 1; }
[ "$svgs" -ge 4 ] || { echo "expected at least 4 SVG plots (cost, bits, misclassification, cancellation), found $svgs"; exit 1; }
timeout 120 "$CHROMIUM" "${flags[@]}" --window-size=1300,2400 --screenshot="$dir/report.png" \
  "file://$dir/report.html" >> "$dir/chromium.log" 2>&1 || true
mkdir -p "${GRAZE_REPORT_SHOT_DIR:-/tmp}"
[ -f "$dir/report.png" ] && cp "$dir/report.png" "${GRAZE_REPORT_SHOT_DIR:-/tmp}/graze-report.png"
echo "report loaded in Chromium with $svgs SVG plots"

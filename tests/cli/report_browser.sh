#!/usr/bin/env bash
# report_browser.sh TOOL SOURCE_DIR WORK [DATA_DIR]: the --html report page of
# `animopt optimize`, checked in headless Chromium by tools/browser/report_check.mjs
# (its tables, a card per channel as the JSON report counts them, a world error plot
# per animation, no key above its tolerance, plots not blank, no errors, no requests):
# on the walker and rigid samples and, where DATA_DIR exists, on every file there.
# Exits 77 (skipped) without node, Chromium or tools/browser's node modules.
set -u
tool="$1"; source="$2"; work="$3"; data="${4:-}"
chromium="${ANIMOPT_CHROMIUM:-/usr/bin/chromium}"
command -v node > /dev/null || { echo "skipped: no node"; exit 77; }
[[ -x "$chromium" ]] || { echo "skipped: no Chromium at $chromium"; exit 77; }
[[ -d "$source/tools/browser/node_modules/playwright-core" ]] || { echo "skipped: no tools/browser/node_modules (scripts/setup)"; exit 77; }
work="$work/report-browser"
rm -rf "$work"; mkdir -p "$work"
inputs=("$source/samples/walker.glb" "$source/samples/rigid.gltf")
if [[ -d "$data" ]]; then
  for f in "$data"/*.glb "$data"/*.gltf; do [[ -e "$f" ]] && inputs+=("$f"); done
fi
failed=0
list="$work/pages.json"
echo "[" > "$list"
separator=""
for input in "${inputs[@]}"; do
  name=$(basename "$input"); base="$work/${name//./_}"
  if ! "$tool" optimize "$input" -o "$base.out.glb" --html "$base.html" --report "$base.json" -q; then
    echo "FAIL: optimize $name"; failed=$((failed + 1)); continue
  fi
  # Cards: the simplified channels (at most 120); world plots: one per animation in the
  # world-bound mode (the default).
  node -e '
    const [report, html, png, separator] = process.argv.slice(1);
    const r = JSON.parse(require("fs").readFileSync(report, "utf8"));
    let cards = 0;
    for (const a of r.animations) for (const c of a.channel_reports) cards += c.simplified ? 1 : 0;
    console.log(separator + JSON.stringify({file: html, screenshot: png, cards: Math.min(cards, 120),
                                           animations: r.animations.length}));' \
    "$base.json" "$base.html" "$base.png" "$separator" >> "$list" || { echo "FAIL: the JSON report of $name"; failed=$((failed + 1)); }
  separator=","
done
echo "]" >> "$list"
node "$source/tools/browser/report_check.mjs" "$list" > "$work/check.json"
status=$?
[[ $status -eq 77 ]] && { cat "$work/check.json"; exit 77; }
[[ $status -ne 0 ]] && failed=$((failed + 1))
echo "${#inputs[@]} report pages checked in Chromium, $failed failed"
[[ $failed -eq 0 ]]

#!/usr/bin/env bash
# render_svg.sh TOOL SAMPLE WORK: the key-posture SVG renders in headless Chromium to a
# picture that is not blank (a blank page of the same size compresses to a few KB).
# Exits 77 (skipped) where Chromium is not installed.
set -u
tool="$1"; sample="$2"; work="$3"
browser=$(command -v chromium || command -v chromium-browser || true)
[[ -n "$browser" ]] || { echo "skipped: no chromium"; exit 77; }
mkdir -p "$work"
"$tool" keyposes "$sample" --count 12 --svg "$work/keyposes.svg" --html "$work/keyposes.html" > /dev/null || exit 1
render() {
  "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$(mktemp -d)" --hide-scrollbars \
    --window-size=1280,900 --screenshot="$2" "file://$1" > /dev/null 2>&1
}
printf '<svg xmlns="http://www.w3.org/2000/svg" width="1280" height="900"><rect width="100%%" height="100%%" fill="#fff"/></svg>' > "$work/blank.svg"
render "$work/keyposes.svg" "$work/keyposes.png"
render "$work/blank.svg" "$work/blank.png"
render "$work/keyposes.html" "$work/keyposes-html.png"
size=$(stat -c %s "$work/keyposes.png" 2>/dev/null || echo 0)
blank=$(stat -c %s "$work/blank.png" 2>/dev/null || echo 0)
html=$(stat -c %s "$work/keyposes-html.png" 2>/dev/null || echo 0)
echo "keyposes.png $size bytes, keyposes-html.png $html bytes, blank.png $blank bytes"
[[ $blank -gt 0 && $size -gt $((blank * 4)) && $html -gt $((blank * 4)) ]]

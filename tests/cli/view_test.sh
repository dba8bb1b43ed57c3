#!/usr/bin/env bash
# view_test.sh MODE TOOL SOURCE_DIR WORK [DATA_DIR]: `animopt view` pages checked in
# headless Chromium by tools/browser/view_check.mjs (what is on the page, not only
# that it exists).
#   MODE samples: the walker sample against its optimized copy, against a Draco copy,
#     and a .gltf with an external .bin and image; the same inputs give the same bytes.
#   MODE shared: every .gltf/.glb of DATA_DIR against itself.
# Exits 77 (skipped) without node, Chromium, the node modules of tools/browser or
# tools/viewer (scripts/setup installs them), or (shared) without DATA_DIR.
set -u
mode="$1"; tool="$2"; source="$3"; work="$4"; data="${5:-}"
chromium="${ANIMOPT_CHROMIUM:-/usr/bin/chromium}"
command -v node > /dev/null || { echo "skipped: no node"; exit 77; }
[[ -x "$chromium" ]] || { echo "skipped: no Chromium at $chromium"; exit 77; }
[[ -d "$source/tools/browser/node_modules/playwright-core" ]] || { echo "skipped: no tools/browser/node_modules (scripts/setup)"; exit 77; }
[[ -f "$source/tools/viewer/node_modules/three/build/three.min.js" ]] || { echo "skipped: no tools/viewer/node_modules (scripts/setup)"; exit 77; }
if [[ "$mode" == shared && ! -d "$data" ]]; then echo "skipped: no $data"; exit 77; fi
unset ANIMOPT_THREE_DIR  # the binary's default: build/share/animopt/three, configure's link to tools/viewer

work="$work/view-$mode"
rm -rf "$work"; mkdir -p "$work/shots"
fail() { echo "FAIL: $*"; exit 1; }
pages=()
# page NAME DIR ORIGINAL OPTIMIZED MOVES MAX_OFFSET_PERCENT WARNINGS
page() {
  pages+=("{\"name\": \"$1\", \"dir\": \"$2\", \"original\": \"$3\", \"optimized\": \"$4\", \"moves\": $5, \"max_offset_percent\": $6, \"warnings\": $7}")
}
# view NAME ORIGINAL OPTIMIZED: runs animopt view into $work/NAME; prints its warnings count.
view() {
  "$tool" view "$2" "$3" -o "$work/$1" > "$work/$1.out" 2> "$work/$1.err" || fail "view $1 exited $?: $(cat "$work/$1.err")"
  grep -q " -> $work/$1/index.html\$" "$work/$1.out" || fail "view $1 printed: $(cat "$work/$1.out")"
  grep -v '^warning: ' "$work/$1.err" | grep -q . && fail "view $1: unexpected output on stderr: $(cat "$work/$1.err")"
  grep -c '^warning: ' "$work/$1.err"
}

if [[ "$mode" == samples ]]; then
  walker="$source/samples/walker.glb"
  "$tool" optimize "$walker" -o "$work/x.glb" -q || fail "optimize"
  "$tool" optimize "$walker" -o "$work/xd.glb" -q --draco || fail "optimize --draco"
  [[ $(view walker "$walker" "$work/x.glb") == 0 ]] || fail "walker: warnings: $(cat "$work/walker.err")"
  for f in index.html viewer.js models.js three.min.js GLTFLoader.js OrbitControls.js three-LICENSE.txt; do
    [[ -s "$work/walker/$f" ]] || fail "walker: no $f"
  done
  [[ -e "$work/walker/draco_decoder.js" ]] && fail "walker: the Draco decoder copied without Draco meshes"
  # Deterministic: a second run writes the same bytes.
  view walker2 "$walker" "$work/x.glb" > /dev/null
  diff -r "$work/walker" "$work/walker2" > /dev/null || fail "two runs differ"
  # The default folder: beside the optimized file, named after it.
  (cd "$work" && "$tool" view "$walker" x.glb > /dev/null) || fail "view without -o"
  [[ -f "$work/x.view/index.html" ]] || fail "view without -o wrote no x.view/index.html"
  # Draco meshes decode on the page.
  view draco "$walker" "$work/xd.glb" > /dev/null
  [[ -s "$work/draco/draco_decoder.js" ]] || fail "draco: no draco_decoder.js"
  # A .gltf with its buffer and an image in files beside it (the page embeds both).
  mkdir -p "$work/ext/tex"
  "$tool" copy "$walker" "$work/ext/walker.gltf" > /dev/null || fail "copy to .gltf"
  printf '%s' 'iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAIAAAD91JpzAAAAE0lEQVR4nGP4z8Dw//9/MGb4DwA31gf5ZWR3LQAAAABJRU5ErkJggg==' | base64 -d > "$work/ext/tex/checker.png"
  sed -i 's|"materials" *: *\[|"images":[{"uri":"tex/checker.png"}],"textures":[{"source":0}],&|; s|"pbrMetallicRoughness" *: *{|&"baseColorTexture":{"index":0},|' "$work/ext/walker.gltf"
  grep -q '"baseColorTexture"' "$work/ext/walker.gltf" || fail "could not add an image to walker.gltf"
  [[ $(view ext "$work/ext/walker.gltf" "$work/x.glb") == 0 ]] || fail "ext: warnings: $(cat "$work/ext.err")"
  grep -q '"tex/checker.png":"data:image/png;base64,' "$work/ext/models.js" || fail "ext: the image is not embedded"
  page walker "$work/walker" "$walker" "$work/x.glb" true 0.2 0
  page draco "$work/draco" "$walker" "$work/xd.glb" true 0.2 0
  page ext "$work/ext" "$work/ext/walker.gltf" "$work/x.glb" true 0.2 0
else
  for input in "$data"/*.glb "$data"/*.gltf; do
    [[ -e "$input" ]] || continue
    name=$(basename "$input"); name="${name//./_}"
    warnings=$(view "$name" "$input" "$input")
    page "$name" "$work/$name" "$input" "$input" false 0 "$warnings"
  done
  [[ ${#pages[@]} -gt 0 ]] || fail "no .gltf or .glb in $data"
fi

spec="$work/spec.json"
{ printf '{"out": "%s", "pages": [' "$work/shots"; (IFS=,; printf '%s' "${pages[*]}"); printf ']}\n'; } > "$spec"
node "$source/tools/browser/view_check.mjs" "$spec"

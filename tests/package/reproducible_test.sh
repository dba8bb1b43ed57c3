#!/usr/bin/env bash
# reproducible_test.sh TOOL SAMPLES WORK: the output bytes do not depend on the working
# folder, absolute paths or the time. Copies of the inputs in two folders, optimized
# from each with relative paths (and once with absolute ones, a second later), give
# identical .glb, .gltf and .bin bytes, identical copied images, and identical reports
# once their times are removed.
set -u
tool="$1"; samples="$2"; work="$3/reproducible"
source "$(dirname "${BASH_SOURCE[0]}")/make_inputs.sh"
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"; mkdir -p "$work/one/place" "$work/another/deeper/place"
for dir in "$work/one/place" "$work/another/deeper/place"; do
  cp "$samples/walker.glb" "$dir/" && make_gltf_with_image "$tool" "$samples" "$dir/in" hero 2> "$work/inputs.err" ||
    fail "inputs in $dir: $(ls -l "$tool" 2>&1) $(cat "$work/inputs.err")"
done
run() {  # DIR: optimizes from DIR with relative paths
  (cd "$1" && mkdir -p out && "$tool" optimize walker.glb -o out/walker.glb -q --report out/walker.json &&
     "$tool" optimize in/hero.gltf -o out/hero.gltf -q --report out/hero.json) || fail "optimize in $1"
}
run "$work/one/place"
sleep 1.1
run "$work/another/deeper/place"
a="$work/one/place/out" b="$work/another/deeper/place/out"
for f in walker.glb hero.gltf hero.bin tex/hero.png; do
  [[ -s "$a/$f" ]] || fail "no $f written"
  cmp -s "$a/$f" "$b/$f" || fail "$f differs between the two folders"
done
grep -q '"uri" *: *"hero.bin"' "$a/hero.gltf" || fail "hero.gltf does not name hero.bin relatively"
grep -qF "$work" "$a/hero.gltf" "$a/walker.glb" && fail "an output holds the absolute path of its folder"
# Absolute paths, from another working folder: the same bytes.
(cd / && "$tool" optimize "$work/one/place/walker.glb" -o "$work/abs.glb" -q) || fail "optimize with absolute paths"
cmp -s "$a/walker.glb" "$work/abs.glb" || fail "walker.glb differs when given by absolute path"
# The reports: the same once the times are removed.
strip_times() {
  python3 -c 'import json,sys
def scrub(o):
    if isinstance(o, dict):
        return {k: (0 if k == "stages" or "second" in k or k.endswith("_ms") else scrub(v)) for k, v in o.items()}
    return [scrub(v) for v in o] if isinstance(o, list) else o
print(json.dumps(scrub(json.load(open(sys.argv[1]))), sort_keys=True))' "$1"
}
for f in walker.json hero.json; do
  [[ "$(strip_times "$a/$f")" == "$(strip_times "$b/$f")" ]] || fail "$f differs beyond its times"
done
echo "reproducible: all checks passed"

#!/usr/bin/env bash
# meshopt_test.sh TOOL SOURCE_DIR WORK: `--compress` outputs through the CLI (also with
# --draco; the glTF-Validator finds no error where it is installed).
#  - inspect shows the stored and decoded bytes (text and --json), compare measures them;
#  - three.js's GLTFLoader with its MeshoptDecoder loads and plays them in headless
#    Chromium (tools/browser/meshopt_check.mjs): no console error, the joints move, and
#    the joints' world offset from the original (measured on the page) is within the
#    bound (0.1% of the reference size, the planner's filters included; the lossless
#    copy: 0);
#  - a compressed file with a corrupt stream is refused (exit 2) and nothing is written.
# The browser part exits 77 (skipped) without node, Chromium or the node modules.
set -u
tool="$1"; source="$2"; work="$3/meshopt"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
walker="$source/samples/walker.glb"
"$tool" optimize "$walker" -o "$work/x.glb" --compress -q --report "$work/x.json" --html "$work/x.html" ||
  fail "optimize --compress"
python3 - "$work/x.json" <<'PY' || fail "--report: no meshopt sizes"
import json, sys
m = json.load(open(sys.argv[1]))["meshopt"]
assert m["before"]["views_compressed"] == 0 and m["after"]["views_compressed"] > 0, m
assert m["after"]["mesh"] == {"encoded": 36172, "decoded": 84912}, m
assert m["after"]["animation"]["encoded"] < m["after"]["animation"]["decoded"], m
PY
grep -q '<table id="meshopt"><tr><th>EXT_meshopt_compression ([0-9]* views)</th><th>stored</th><th>decoded</th>' "$work/x.html" ||
  fail "--html: no stored / decoded table"
"$tool" optimize "$work/x.glb" -o "$work/xx.glb" --compress --reoptimize 2> "$work/xx.err" > /dev/null ||
  fail "optimize --compress of a compressed file"
grep -q "EXT_meshopt_compression data was decoded, and is encoded again (--compress)" "$work/xx.err" ||
  fail "optimize --compress of a compressed file warned: $(cat "$work/xx.err")"
[[ $(stat -c %s "$work/xx.glb") -le $(stat -c %s "$work/x.glb") ]] || fail "optimize --compress of a compressed file: larger"
"$tool" sweep "$work/x.glb" --steps 2 --compress --json > "$work/sweep.json" || fail "sweep --compress of a compressed file"
python3 - "$work/sweep.json" "$work/x.glb" <<'PY' || fail "sweep --compress: a row not smaller"
import json, os, sys
rows = json.load(open(sys.argv[1]))["rows"]
assert len(rows) == 2 and rows[-1]["file_bytes"] < os.path.getsize(sys.argv[2]), rows
PY
"$tool" optimize "$walker" -o "$work/p.glb" -q || fail "optimize"
"$tool" copy "$walker" "$work/c.glb" --compress > "$work/copy.out" || fail "copy --compress"
grep -q '^meshopt: 39 views compressed; stored/decoded bytes: animation 86704/159864, mesh 36172/84912' "$work/copy.out" ||
  fail "copy --compress printed: $(cat "$work/copy.out")"
[[ $(stat -c %s "$work/x.glb") -lt $(stat -c %s "$work/p.glb") ]] || fail "the compressed output is not smaller"
"$tool" inspect "$work/x.glb" > "$work/inspect.txt" || fail "inspect"
grep -q '^  EXT_meshopt_compression: [0-9]* views compressed; stored / decoded bytes: animation [0-9]* / [0-9]*, mesh 36172 / 84912' \
  "$work/inspect.txt" || fail "inspect: $(head -4 "$work/inspect.txt")"
"$tool" inspect --json "$work/c.glb" > "$work/inspect.json" || fail "inspect --json"
python3 - "$work/inspect.json" <<'PY' || fail "inspect --json: no meshopt object"
import json, sys
m = json.load(open(sys.argv[1]))["meshopt"]
assert m["views_compressed"] == 39 and m["animation"] == {"encoded": 86704, "decoded": 159864}, m
assert m["mesh"] == {"encoded": 36172, "decoded": 84912}, m
PY
"$tool" inspect --json "$work/p.glb" | grep -q '"meshopt"' && fail "inspect --json: meshopt in an uncompressed file"
"$tool" compare "$walker" "$work/x.glb" > /dev/null || fail "compare: not within the bound"
"$tool" optimize "$walker" -o "$work/d.glb" --draco --compress > "$work/d.out" || fail "optimize --draco --compress"
grep -q '^meshopt: [1-9][0-9]* views compressed' "$work/d.out" || fail "--draco --compress: $(cat "$work/d.out")"
# The planner's filters (chosen by encoded bytes, verified): QUATERNION rotations, the
# output within its bound.
"$tool" optimize "$walker" -o "$work/q.glb" --compress -q || fail "optimize --compress"
grep -aq '"filter":"QUATERNION"' "$work/q.glb" || fail "--compress: no QUATERNION view"
"$tool" compare "$walker" "$work/q.glb" > /dev/null || fail "--compress: filtered output not within the bound"
"$tool" view "$walker" "$work/x.glb" -o "$work/xv" > /dev/null || fail "view of a compressed output"
[[ -s "$work/xv/index.html" && -s "$work/xv/models.js" ]] || fail "view wrote no page"
if [[ -d "$source/tools/validator/node_modules/gltf-validator" ]] && command -v node > /dev/null; then
  for f in x c d q; do
    "$source/scripts/validate" "$work/$f.glb" | grep -q '"numErrors":0,' || fail "validator: $f.glb: $("$source/scripts/validate" "$work/$f.glb")"
  done
fi
# The lossless copy plays exactly as the input.
"$tool" compare "$walker" "$work/c.glb" --max-error 0 > "$work/cmp.txt" || fail "compare the compressed copy with the input"
grep -q "max 0 (0%)" "$work/cmp.txt" || fail "the compressed copy differs from the input: $(cat "$work/cmp.txt")"

# A corrupt stream: the first compressed view's header byte.
python3 - "$work/x.glb" "$work/broken.glb" <<'PY' || fail "could not corrupt a stream"
import json, struct, sys
data = bytearray(open(sys.argv[1], "rb").read())
length = struct.unpack_from("<I", data, 12)[0]
j = json.loads(data[20:20 + length])
view = next(v for v in j["bufferViews"] if "extensions" in v)
data[20 + length + 8 + view["extensions"]["EXT_meshopt_compression"].get("byteOffset", 0)] ^= 0xFF
open(sys.argv[2], "wb").write(data)
PY
for command in "optimize $work/broken.glb -o $work/b1.glb --compress" "copy $work/broken.glb $work/b1.glb --compress"; do
  rm -f "$work/b1.glb"
  out=$($tool $command 2>&1); code=$?
  [[ $code == 2 ]] || fail "$command: exit $code, expected 2: $out"
  grep -Eq "^error: .*bufferView [0-9]+ EXT_meshopt_compression: compressed data cannot be decoded" <<<"$out" || fail "$command: $out"
  [[ -e "$work/b1.glb" ]] && fail "$command: wrote $work/b1.glb"
done

command -v node > /dev/null || { echo "skipped (browser): no node"; exit 77; }
[[ -d "$source/tools/browser/node_modules/playwright-core" ]] || { echo "skipped (browser): no tools/browser/node_modules"; exit 77; }
[[ -f "$source/tools/viewer/node_modules/three/examples/jsm/libs/meshopt_decoder.module.js" ]] ||
  { echo "skipped (browser): no tools/viewer/node_modules"; exit 77; }
bound=$("$tool" inspect --json "$walker" | python3 -c 'import json,sys; print(json.load(sys.stdin)["reference"]["size"] * 0.001)')
node "$source/tools/browser/meshopt_check.mjs" "$walker" "$work/x.glb" "$bound" "$work/x.png" || exit $?
node "$source/tools/browser/meshopt_check.mjs" "$walker" "$work/c.glb" 0 "$work/c.png" || exit $?
node "$source/tools/browser/meshopt_check.mjs" "$walker" "$work/d.glb" "$bound" "$work/d.png" || exit $?
# Filtered by the planner: the page's offset within the bound, as a player decodes it.
node "$source/tools/browser/meshopt_check.mjs" "$walker" "$work/q.glb" "$bound" "$work/q.png" || exit $?
echo "PASS"

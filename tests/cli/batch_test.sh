#!/usr/bin/env bash
# batch_test.sh TOOL SAMPLES WORK: `animopt optimize` on several files and a folder.
# - A folder is searched recursively; outputs keep the path below it under --out-dir.
# - --continue-on-error goes on past a broken file, the exit status is that file's
#   (2), the last line names it, and the aggregate --report has every file.
# - Without it, the first failure stops the batch: later files are not written.
# - Several files need --out-dir; -o with several is a usage error; two inputs with
#   one output path are refused before anything is written.
# - Off a terminal (here: stderr is a file) no progress line is printed; on one
#   (script(1) gives a pseudo-terminal) it is, and --quiet silences it.
set -u
tool="$1"; samples="$2"; work="$3/batch"
rm -rf "$work"; mkdir -p "$work/in/sub" "$work/in2"
fail() { echo "FAIL: $*"; exit 1; }
cp "$samples/rigid.gltf" "$work/in/rigid.gltf"
cp "$samples/walker.glb" "$work/in/sub/walker.glb"
echo '{' > "$work/in/sub/x_broken.gltf"
echo '{' > "$work/in2/a_broken.gltf"
cp "$samples/rigid.gltf" "$work/in2/b_rigid.gltf"

"$tool" optimize "$work/in" --out-dir "$work/out" --continue-on-error --report "$work/r.json" \
  > "$work/stdout" 2> "$work/stderr"
code=$?
[[ $code == 2 ]] || fail "continue-on-error: exit $code, expected 2"
[[ -f "$work/out/rigid.gltf" && -f "$work/out/rigid.bin" && -f "$work/out/sub/walker.glb" ]] || fail "outputs missing"
[[ ! -e "$work/out/sub/x_broken.gltf" ]] || fail "a broken input was written"
tail -1 "$work/stderr" | grep -q "^error: 1 of 3 files failed: .*x_broken.gltf$" || fail "the failed file is not named"
grep -q $'^total (2 of 3 files)\tfailed' "$work/stdout" || fail "no summary table"
node -e '
  const r = JSON.parse(require("fs").readFileSync(process.argv[1]));
  if (r.schema !== "animopt-batch-report" || r.files.length !== 3 || r.totals.failed !== 1) process.exit(1);
  if (!r.files[0].ok || r.files[0].report.output.file_bytes <= 0 || r.files[2].ok) process.exit(1);
  if (r.totals.keys_before !== r.files[0].report.input.keys + r.files[1].report.input.keys) process.exit(1);
' "$work/r.json" 2>/dev/null || { command -v node >/dev/null && fail "aggregate report"; }
grep -q $'\r' "$work/stderr" && fail "a progress line off a terminal"
"$tool" optimize "$work/out/sub/walker.glb" -o "$work/check.glb" -q 2>&1 | grep -q . && fail "an output does not load quietly"

"$tool" optimize "$work/in2" --out-dir "$work/out2" -q 2> "$work/stderr2"
code=$?
[[ $code == 2 ]] || fail "stop at first error: exit $code"
[[ ! -e "$work/out2/b_rigid.gltf" ]] || fail "a file after the failure was written"

"$tool" optimize "$samples/rigid.gltf" "$samples/walker.glb" -o "$work/x.glb" 2>/dev/null && fail "-o with two inputs"
"$tool" optimize "$samples/rigid.gltf" "$samples/walker.glb" 2>/dev/null && fail "two inputs without --out-dir"
"$tool" optimize "$samples/rigid.gltf" "$work/in/rigid.gltf" --out-dir "$work/out4" 2> "$work/stderr4"
[[ $? == 1 ]] && grep -q "two inputs" "$work/stderr4" || fail "an output path collision is not refused"
[[ ! -e "$work/out4" ]] || [[ -z "$(ls -A "$work/out4")" ]] || fail "a collision wrote something"
"$tool" optimize "$samples/rigid.gltf" "$samples/walker.glb" --out-dir "$work/out5" -q || fail "two files"
[[ -f "$work/out5/rigid.gltf" && -f "$work/out5/walker.glb" ]] || fail "two files: outputs"

if command -v script >/dev/null 2>&1; then
  script -qec "'$tool' optimize '$samples/rigid.gltf' '$samples/walker.glb' --out-dir '$work/out6'" /dev/null \
    > "$work/tty" 2>&1
  grep -q '\[2/2\]' "$work/tty" || fail "no progress line on a terminal"
  script -qec "'$tool' optimize '$samples/rigid.gltf' '$samples/walker.glb' --out-dir '$work/out7' -q" /dev/null \
    > "$work/tty_quiet" 2>&1
  [[ ! -s "$work/tty_quiet" ]] || fail "--quiet printed on a terminal"
fi
echo "batch: ok"

#!/usr/bin/env bash
# depfile_test.sh TOOL SAMPLES WORK: optimize --depfile. The depfile names the output
# and every file the run read (the .gltf, its .bin, its image), with spaces escaped
# the Make way; it is written only when the output is, and atomically; a batch has one
# rule a written output; Make reads it back (a touched .bin makes the output out of date).
set -u
tool="$1"; samples="$2"; work="$3/depfile"
source "$(dirname "${BASH_SOURCE[0]}")/make_inputs.sh"
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"; mkdir -p "$work/my assets" "$work/out"
cd "$work"
make_gltf_with_image "$tool" "$samples" "my assets" "hero 1" || fail "could not make the .gltf with an image"

"$tool" optimize "my assets/hero 1.gltf" -o "out/hero 1.glb" --depfile "out/hero 1.d" -q || fail "optimize exited $?"
expected='out/hero\ 1.glb: \
  my\ assets/hero\ 1.gltf \
  my\ assets/hero\ 1.bin \
  my\ assets/tex/hero\ 1.png'
[[ "$(cat "out/hero 1.d")" == "$expected" ]] || fail "depfile: $(cat "out/hero 1.d")"
ls -a out | grep -q '\.tmp' && fail "a temporary file stayed: $(ls -a out)"

# A .glb reads itself only.
"$tool" optimize "$samples/walker.glb" -o out/w.glb --depfile out/w.d -q || fail "optimize walker"
[[ "$(cat out/w.d)" == "out/w.glb: \\
  $samples/walker.glb" ]] || fail "walker depfile: $(cat out/w.d)"

# Not written when the output is not: a failed write (exit 4), a bad input (exit 2).
"$tool" optimize "$samples/walker.glb" -o out/no/such/x.glb --depfile out/fail.d -q 2> /dev/null
[[ $? == 4 ]] || fail "a failed write did not exit 4"
[[ -e out/fail.d ]] && fail "depfile written for a failed write"
printf 'not json' > bad.gltf
"$tool" optimize bad.gltf -o out/bad.glb --depfile out/bad.d -q 2> /dev/null
[[ $? == 2 ]] || fail "a bad input did not exit 2"
[[ -e out/bad.d ]] && fail "depfile written for a bad input"

# A batch: one rule a written output; the failed file has none.
mkdir -p batch/in && cp "$samples/walker.glb" batch/in/a.glb && cp bad.gltf batch/in/b.gltf
"$tool" optimize batch/in --out-dir batch/out --continue-on-error --depfile batch/all.d -q 2> /dev/null
[[ "$(cat batch/all.d)" == "batch/out/a.glb: \\
  batch/in/a.glb" ]] || fail "batch depfile: $(cat batch/all.d)"

# '$' and '#' too, and Make reads the file: the output is up to date, then a touched
# .bin makes it out of date.
mkdir -p 'odd$#dir'
make_gltf_with_image "$tool" "$samples" 'odd$#dir' m || fail "could not make odd\$#dir/m.gltf"
"$tool" optimize 'odd$#dir/m.gltf' -o out/m.glb --depfile out/m.d -q || fail "optimize odd"
grep -qF 'odd$$\#dir/m.bin' out/m.d || fail "odd depfile: $(cat out/m.d)"
if command -v make > /dev/null; then
  printf 'include out/m.d\nout/m.glb:\n\ttouch $@\n' > Makefile
  make -q out/m.glb || fail "make: out/m.glb not up to date after the run"
  sleep 1.1; touch 'odd$#dir/m.bin'
  make -q out/m.glb && fail "make: out/m.glb up to date after its .bin changed"
fi
echo "depfile: all checks passed"

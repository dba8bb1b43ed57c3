#!/usr/bin/env bash
# kill_test.sh TOOL SAMPLES WORK [KILLS]: kills `animopt optimize` at random moments
# while it writes over an existing output, KILLS times (default 100) with SIGKILL,
# then KILLS/2 times with SIGTERM, and checks after each kill:
#   - the output is the old file or the complete new one, byte for byte, never a
#     part (for .gltf: the .gltf and the .bin each; together they are either both old,
#     both new, or, only if SIGKILL lands between the two renames, new .bin + old .gltf);
#   - after SIGTERM (the handler runs) no temporary file is left;
#   - the kills really spread over the run: both outcomes occur, and some SIGKILLs
#     land while the temporary files are being written (they are left behind: no
#     handler runs on SIGKILL).
# ANIMOPT_TEST_SLOW_WRITE makes the tool sleep after each 64 KiB it writes, so that
# the writing phase is long enough to be hit.
set -u
tool=$1 samples=$2 work=$3 kills=${4:-100}
dir=$work/kill
rm -rf "$dir"
mkdir -p "$dir/ref" "$dir/run"
input=$samples/walker.glb
export ANIMOPT_TEST_SLOW_WRITE=20000

fail() {
  echo "kill_test: $*" >&2
  exit 1
}

# The old outputs (a plain copy) and the new ones (what optimize writes).
for ext in glb gltf; do
  "$tool" copy "$input" "$dir/ref/old.$ext" >/dev/null || fail "copy failed"
  "$tool" optimize "$input" -o "$dir/ref/out.$ext" -q || fail "optimize failed"
done
mv "$dir/ref/old.gltf" "$dir/ref/old_main.gltf"
sed 's/"old\.bin"/"out.bin"/' "$dir/ref/old_main.gltf" >"$dir/ref/old.gltf"  # names the .bin as out.gltf would
cmp -s "$dir/ref/old.glb" "$dir/ref/out.glb" && fail "old and new outputs are the same; the test would prove nothing"

start=$(date +%s%N)
"$tool" optimize "$input" -o "$dir/run/timing.glb" -q
runtime_us=$(( ($(date +%s%N) - start) / 1000 ))
rm -f "$dir/run/timing.glb"

# state FILE OLD NEW -> old | new | other
state() {
  if cmp -s "$1" "$2"; then echo old; elif cmp -s "$1" "$3"; then echo new; else echo other; fi
}

declare -A seen
run_kills() {
  local signal=$1 count=$2
  for ((i = 0; i < count; i++)); do
    local ext=glb
    ((i % 2)) && ext=gltf
    rm -f "$dir/run/"*
    cp "$dir/ref/old.$ext" "$dir/run/out.$ext"
    [ "$ext" = gltf ] && cp "$dir/ref/old.bin" "$dir/run/out.bin"
    local delay_us=$(( (RANDOM * 32768 + RANDOM) % (runtime_us + runtime_us / 5 + 1) ))
    "$tool" optimize "$input" -o "$dir/run/out.$ext" -q &
    local pid=$!
    sleep "$(printf '%d.%06d' $((delay_us / 1000000)) $((delay_us % 1000000)))"
    kill "-$signal" "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    local main bin=""
    main=$(state "$dir/run/out.$ext" "$dir/ref/old.$ext" "$dir/ref/out.$ext")
    [ "$main" = other ] && fail "$signal after ${delay_us} us: out.$ext is neither the old nor the new file"
    if [ "$ext" = gltf ]; then
      bin=$(state "$dir/run/out.bin" "$dir/ref/old.bin" "$dir/ref/out.bin")
      [ "$bin" = other ] && fail "$signal after ${delay_us} us: out.bin is neither the old nor the new file"
      [ "$main" = new ] && [ "$bin" = old ] && fail "$signal after ${delay_us} us: the new .gltf names the old .bin"
      [ "$signal" = TERM ] && [ "$main" = old ] && [ "$bin" = new ] &&
        fail "TERM after ${delay_us} us: new .bin beside the old .gltf"
    fi
    local stray
    stray=$(ls "$dir/run" | grep -F '.animopt-' || true)
    [ "$signal" = TERM ] && [ -n "$stray" ] && fail "TERM after ${delay_us} us left temporary files: $stray"
    [ "$signal" = KILL ] && [ -n "$stray" ] && seen[KILL-writing]=$(( ${seen[KILL-writing]:-0} + 1 ))
    seen[$signal-$main]=$(( ${seen[$signal-$main]:-0} + 1 ))
  done
}

run_kills KILL "$kills"
run_kills TERM $((kills / 2))
echo "kill_test: $kills SIGKILL, $((kills / 2)) SIGTERM over ${runtime_us} us runs:" \
  "KILL old ${seen[KILL-old]:-0} (${seen[KILL-writing]:-0} while writing) new ${seen[KILL-new]:-0}, TERM old ${seen[TERM-old]:-0} new ${seen[TERM-new]:-0}"
for outcome in KILL-old KILL-writing KILL-new TERM-old; do
  [ "${seen[$outcome]:-0}" -gt 0 ] || fail "no kill ended as $outcome: the kills did not spread over the run"
done
exit 0

#!/usr/bin/env bash
# many_clips.sh TOOL MAKE_MOCAP WORK: the many-animations input of issue 24 as the
# benchmark makes it (make_mocap --clips 2000, scripts/bench-clips: 2,000 clips of 30
# keys at 30 Hz on a 24-joint humanoid, the root and 6 joints moved by each, values
# from a pool of 40 accessors the clips share), optimized with the defaults:
# - every one of the 2,000 animations is planned and its plan verified (-v: at least
#   one verification each);
# - the file is written as it was, byte for byte, with the warning that says why:
#   the clips read a shared pool, so an output with each channel's kept keys in
#   accessors of its own is larger than the input (gltfpack, which does that, writes
#   6.7 MB from the 1.7 MB input);
# - the report says the same: 2,000 animations, 420,000 keys before and after, world
#   error 0 each; and `compare` measures the output within the bound.
# Skipped (77) in the sanitizer build (ANIMOPT_MANY_CLIPS=skip): there the 200-clip
# test (ManyAnimations) covers the planning, the bound and the thread counts.
set -u
tool="$1"; make_mocap="$2"; work="$3/many_clips"
[[ "${ANIMOPT_MANY_CLIPS:-}" == skip ]] && { echo "skipped in this build"; exit 77; }
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$make_mocap" "$work/in.glb" --clips 2000 > "$work/make.txt" || fail "make_mocap"
grep -q "2000 animations of 30 keys on 24 joints, 420000 keys" "$work/make.txt" || fail "input: $(cat "$work/make.txt")"
"$tool" optimize "$work/in.glb" -o "$work/out.glb" -v --report "$work/report.json" > "$work/out.txt" 2>&1 ||
  fail "optimize: $(tail -3 "$work/out.txt")"
grep -q "warning: .*in.glb: nothing made the file smaller: written as it was" "$work/out.txt" || fail "no warning"
cmp -s "$work/in.glb" "$work/out.glb" || fail "the output differs from the input"
planned=$(grep -c "^  animation [0-9]* 'clip[0-9]*': world error .*; [1-9][0-9]* verifications" "$work/out.txt")
[[ "$planned" == 2000 ]] || fail "animations planned and verified: $planned, expected 2000"
python3 - "$work/report.json" <<'PY' || fail "report"
import json, sys
r = json.load(open(sys.argv[1]))
a = r["animations"]
assert len(a) == 2000, len(a)
assert sum(x["keys_before"] for x in a) == 420000
assert all(x["keys_after"] == x["keys_before"] == 210 for x in a)
assert all(x["world_error"]["max_error"] == 0 for x in a)
assert any("written as it was" in w for w in r["warnings"]), r["warnings"]
PY
"$tool" compare "$work/in.glb" "$work/out.glb" > "$work/compare.txt" || fail "compare: $(tail -2 "$work/compare.txt")"
echo "ok: 2,000 animations planned and verified, written as they were"

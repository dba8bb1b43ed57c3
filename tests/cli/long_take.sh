#!/usr/bin/env bash
# long_take.sh TOOL MAKE_MOCAP WORK: a take long enough for the guided search, whose
# verifications measure the key times only (4 times quicker), then the plan in full.
# - 40 joints, 120 Hz, 60 s (295,241 keys): a full verification measures 4.6e6
#   sample times x points, above the 4e6 where the search turns guided;
# - the output holds the bound measured by `compare` (3 points between keys), and the
#   error optimize reports is that same full measure (to its 4 printed digits);
# - at most 8 verifications, fewer than 45% of the keys;
# - the same bytes with 1 and 2 threads;
# - the report's stages: 40 joints x 7201 frames of bone-samples, the curves' decoding
#   timed apart from the load, the verification's processor time.
set -u
tool="$1"; make_mocap="$2"; work="$3/long_take"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$make_mocap" "$work/in.glb" --seconds 60 --joints 40 > /dev/null || fail "make_mocap"
"$tool" optimize "$work/in.glb" -o "$work/j1.glb" -j 1 -v --report "$work/j1.json" > "$work/j1.txt" ||
  fail "optimize -j 1"
"$tool" optimize "$work/in.glb" -o "$work/j2.glb" -j 2 -q || fail "optimize -j 2"
cmp -s "$work/j1.glb" "$work/j2.glb" || fail "-j 1 and -j 2 wrote different bytes"
"$tool" compare "$work/in.glb" "$work/j1.glb" > "$work/compare.txt"
code=$?
[[ $code == 0 ]] || fail "compare: exit $code: $(cat "$work/compare.txt")"
reported=$(grep -o "animation 0 'take': world error max [0-9.e-]*" "$work/j1.txt" | awk '{print $NF}')
measured=$(grep -o "animation 0 'take': max [0-9.e-]*" "$work/compare.txt" | awk '{print $NF}')
[[ -n "$reported" && -n "$measured" ]] || fail "no error in the outputs"
awk -v a="$reported" -v b="$measured" 'BEGIN { exit !(a == b || (a - b) / b < 1e-3 && (b - a) / b < 1e-3) }' ||
  fail "optimize reports $reported, compare measures $measured"
passes=$(grep -o '[0-9]* verifications' "$work/j1.txt" | awk '{print $1}')
[[ -n "$passes" && $passes -le 8 ]] || fail "verifications: '$passes', expected at most 8"
keys=$(grep -o 'keys 295241 -> [0-9]*' "$work/j1.txt" | awk '{print $NF}')
[[ -n "$keys" && $keys -lt 132858 ]] || fail "keys after: '$keys', expected fewer than 45% of 295241"
grep -q '"bone_samples": 288040$' "$work/j1.json" || fail "bone_samples: expected 40 x 7201 = 288040"
grep -q 'bone-samples 0.288 M, per core: load [0-9.e+]* M/s, curves [0-9.e+]* M/s, simplify [0-9.e+]* M/s' "$work/j1.txt" ||
  fail "no per-stage bone-samples a second in -v"
for stage in load curves simplify verify verify_cpu write; do
  value=$(grep -o "\"$stage\": [0-9.e+-]*" "$work/j1.json" | awk '{print $2}')
  awk -v v="$value" 'BEGIN { exit !(v != "" && v > 0) }' || fail "stages.$stage: '$value', expected a positive time"
done
echo "ok: world error $reported (compare $measured), $passes verifications, $keys of 295241 keys"

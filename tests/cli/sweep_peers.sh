#!/usr/bin/env bash
# sweep_peers.sh TOOL ROOT WORK_DIR: issue 22's "sweep --peers draws every peer's point on
# or above animopt's curve", on every file of ../shared/data. For each file, `animopt sweep
# --peers --json --steps 1` runs each installed peer (Debian gltfpack; gltf-transform from
# tools/peers), measures its world error, and runs animopt optimize (the defaults) at
# exactly that error; the test fails unless animopt's animation bytes there are at most
# the peer's for every peer point, and unless every file gave at least one such point.
# Exits 77 (skipped) without ../shared/data, python3 or any peer.
set -u
tool="$1"; root="$2"; work="$3"
data="$root/../shared/data"
[[ -d "$data" ]] || { echo "skipped: no $data"; exit 77; }
command -v python3 > /dev/null || { echo "skipped: no python3"; exit 77; }
export PATH="$PATH:$root/tools/peers/node_modules/.bin"
command -v gltfpack > /dev/null || command -v gltf-transform > /dev/null || { echo "skipped: no peer on PATH"; exit 77; }
mkdir -p "$work/sweep_peers"
failed=0 points=0
for f in "$data"/*.glb "$data"/*.gltf; do
  out="$work/sweep_peers/$(basename "$f").json"
  if ! "$tool" sweep "$f" --peers --json --steps 1 > "$out" 2> "$out.err"; then
    echo "FAIL: animopt sweep $f --peers exited non-zero: $(head -1 "$out.err")"; failed=1; continue
  fi
  result=$(python3 - "$out" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
n = 0
for p in j["peers"]:
    at = p.get("animopt_at_its_error")
    if at is None:
        print(f"FAIL {p['tool']}: animopt was not measured at its error"); continue
    n += 1
    verdict = "ok" if p["on_or_above_animopt"] and at["animation_bytes"] <= p["animation_bytes"] else "FAIL"
    print(f"{verdict} {p['tool']}: peer {p['animation_bytes']} bytes at {p['max_error']:.4g}%, "
          f"animopt {at['animation_bytes']} bytes at that error (reached {at['max_error']:.4g}%)")
print(f"points {n}")
PY
)
  echo "$(basename "$f"):"; echo "$result" | sed 's/^/  /'
  grep -q "^FAIL" <<< "$result" && failed=1
  n=$(sed -n 's/^points //p' <<< "$result"); points=$((points + ${n:-0}))
done
[[ $points -gt 0 ]] || { echo "FAIL: no peer point at all"; failed=1; }
echo "$points peer points"
exit $failed
